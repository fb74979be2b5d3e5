"""Reads a Parquet file with pyarrow and writes what it found as JSON, in the
shape tests/support/node/read_parquet.mjs writes (num_rows, columns), plus
each column's Arrow type by name (a fixed-size list as list<float32>[N]) and
nullability.

    python3 read_parquet_pyarrow.py IN.parquet OUT.json

INT64 values travel as decimal strings, FLOAT and DOUBLE as the hex digits
of their IEEE bits.
"""
import json
import struct
import sys

import pyarrow as pa
import pyarrow.parquet as pq


def bits32(x):
    return "%08x" % struct.unpack("<I", struct.pack("<f", x))[0]


def bits64(x):
    return "%016x" % struct.unpack("<Q", struct.pack("<d", x))[0]


def type_name(t):
    if pa.types.is_list(t) and pa.types.is_float32(t.value_type):
        return "list<float32>"
    if pa.types.is_fixed_size_list(t) and pa.types.is_float32(t.value_type):
        return "list<float32>[%d]" % t.list_size
    for name, test in (("int64", pa.types.is_int64), ("int32", pa.types.is_int32),
                       ("float32", pa.types.is_float32), ("float64", pa.types.is_float64),
                       ("bool", pa.types.is_boolean), ("string", pa.types.is_string)):
        if test(t):
            return name
    return str(t)


def printer(t):
    if pa.types.is_list(t) or pa.types.is_fixed_size_list(t):
        inner = printer(t.value_type)
        return lambda v: [inner(x) for x in v]
    if pa.types.is_float32(t):
        return bits32
    if pa.types.is_float64(t):
        return bits64
    if pa.types.is_int64(t):
        return str
    return lambda v: v


def main():
    source, target = sys.argv[1:3]
    table = pq.read_table(source)
    result = {
        "num_rows": str(table.num_rows),
        "types": [type_name(f.type) for f in table.schema],
        "nullable": [f.nullable for f in table.schema],
        "columns": [
            {"name": f.name, "values": [printer(f.type)(v) for v in table.column(f.name).to_pylist()]}
            for f in table.schema
        ],
    }
    with open(target, "w", encoding="utf-8") as out:
        json.dump(result, out)


if __name__ == "__main__":
    main()
