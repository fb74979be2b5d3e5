"""Writes Parquet files with pyarrow for the reader's tests
(tests/replay/dataset/parquet_reader_test.cc) and a JSON manifest of them.

    python write_parquet_pyarrow.py OUT_DIR

OUT_DIR/plain.parquet uses only what replay::readParquet reads (data pages
v1, PLAIN, uncompressed; REQUIRED and OPTIONAL columns, lists with empty
ones, several row groups and pages); OUT_DIR/manifest.json holds its values
(INT64 as decimal strings, floats as the hex digits of their IEEE bits) and,
per refused file, the column the refusal should name and a word it should
hold.
"""
import json
import os
import struct
import sys

import pyarrow as pa
import pyarrow.parquet as pq


def bits32(x):
    return "%08x" % struct.unpack("<I", struct.pack("<f", x))[0]


def bits64(x):
    return "%016x" % struct.unpack("<Q", struct.pack("<d", x))[0]


def f32(x):
    return struct.unpack("<f", struct.pack("<f", x))[0]


def main():
    out = sys.argv[1]
    n = 700
    cols = {
        "i64": pa.array([(i * 2654435761) % (1 << 40) - (1 << 39) for i in range(n)], pa.int64()),
        "i32": pa.array([i * 37 - 5000 for i in range(n)], pa.int32()),
        "f32": pa.array([f32(i / 7.0 - 40) for i in range(n)], pa.float32()),
        "f64": pa.array([i / 3.0 for i in range(n)], pa.float64()),
        "flag": pa.array([i % 3 == 0 for i in range(n)], pa.bool_()),
        "text": pa.array(["t%d" % (i % 11) * (i % 4) for i in range(n)], pa.string()),
        "ragged": pa.array([[f32(i + k / 8.0) for k in range(i % 5)] for i in range(n)], pa.list_(pa.float32())),
        "tasks": pa.array([["a%d" % k for k in range((i * 7) % 4)] for i in range(n)], pa.list_(pa.string())),
        "fixed": pa.array([[f32(i - k) for k in range(3)] for i in range(n)], pa.list_(pa.float32(), 3)),
    }
    required = {"i64", "f32", "ragged"}  # REQUIRED in the file: not nullable
    schema = pa.schema([pa.field(k, v.type, nullable=k not in required) for k, v in cols.items()])
    table = pa.table(list(cols.values()), schema=schema)
    plain = dict(use_dictionary=False, compression="none", data_page_version="1.0")
    pq.write_table(table, os.path.join(out, "plain.parquet"), row_group_size=256, data_page_size=512, **plain)

    def printed(name, v):
        t = cols[name].type
        if name == "i64":
            return str(v)
        if name in ("f32",):
            return bits32(v)
        if name == "f64":
            return bits64(v)
        if pa.types.is_list(t) or pa.types.is_fixed_size_list(t):
            return [bits32(x) if pa.types.is_float32(t.value_type) else x for x in v]
        return v

    manifest = {"plain": {k: [printed(k, v) for v in cols[k].to_pylist()] for k in cols}, "refused": []}

    def refused(name, column, word, tbl, **kw):
        pq.write_table(tbl, os.path.join(out, name + ".parquet"), **kw)
        manifest["refused"].append({"file": name + ".parquet", "column": column, "word": word})

    small = table.select(["i64", "f32"])
    # Each file differs from `plain` in the one thing its refusal names: the
    # page version is given where it is not that thing (pyarrow 27 writes v2
    # pages by default).
    refused("default", "i64", "SNAPPY", small, data_page_version="1.0")  # pyarrow's defaults: dictionary, snappy
    refused("snappy", "i64", "SNAPPY", small, use_dictionary=False, compression="snappy", data_page_version="1.0")
    refused("dictionary", "i64", "dictionary", small, use_dictionary=True, compression="none", data_page_version="1.0")
    refused("v2pages", "i64", "v2", small, use_dictionary=False, compression="none", data_page_version="2.0")
    refused("delta", "i64", "DELTA_BINARY_PACKED", small, use_dictionary=False, compression="none",
            data_page_version="1.0", column_encoding={"i64": "DELTA_BINARY_PACKED", "f32": "PLAIN"})
    refused("nulls", "f64", "null", pa.table({"f64": pa.array([1.0, None, 3.0])}), **plain)
    refused("int8", "small", "INT32 with a logical type", pa.table({"small": pa.array([1, 2], pa.int8())}), **plain)
    refused("struct", "pose", "not a LIST (a struct or map)", pa.table({"pose": pa.array([{"x": 1.0}])}), **plain)
    with open(os.path.join(out, "manifest.json"), "w", encoding="utf-8") as f:
        json.dump(manifest, f)


if __name__ == "__main__":
    main()
