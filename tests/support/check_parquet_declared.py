"""Checks that a Parquet file reads back with the types its columns were
declared with, by pyarrow alone and by HF `datasets` (the reader LeRobot
uses), and with the values written.

    python check_parquet_declared.py IN.parquet SPEC.json

SPEC.json: {"columns": [{"name", "kind", "length"?, "shape"?, "values"}]},
kind one of int64, int32, float32, float64, bool, string, list<float32>
(length 0: any), matrix (shape [rows, cols], float32), list<string>. INT64
values come as decimal strings, floats as the hex digits of their IEEE bits.
The expected types are built here from the kinds, with pyarrow's and
datasets' own constructors, not taken from the file. Prints what differs and
exits 1, or prints "ok".
"""
import json
import os
import struct
import sys

import pyarrow as pa
import pyarrow.parquet as pq

problems = []


def check(ok, what):
    if not ok:
        problems.append(what)


def storage_type(c):
    """The Arrow type pyarrow alone should give (no extension registered)."""
    kind = c["kind"]
    flat = {"int64": pa.int64(), "int32": pa.int32(), "float32": pa.float32(), "float64": pa.float64(),
            "bool": pa.bool_(), "string": pa.string()}
    if kind in flat:
        return flat[kind]
    if kind == "list<string>":
        return pa.list_(pa.string())
    if kind == "matrix":
        return pa.list_(pa.list_(pa.float32()))
    return pa.list_(pa.float32(), c["length"]) if c["length"] > 0 else pa.list_(pa.float32())


def decoded(c, v):
    """A written value (as the spec gives it) in the form pyarrow's to_pylist gives."""
    kind = c["kind"]
    if kind == "int64":
        return int(v)
    if kind == "float32":
        return struct.unpack("<f", bytes.fromhex(v)[::-1])[0]
    if kind == "float64":
        return struct.unpack("<d", bytes.fromhex(v)[::-1])[0]
    if kind == "list<float32>":
        return [decoded({"kind": "float32"}, x) for x in v]
    if kind == "matrix":
        flat = [decoded({"kind": "float32"}, x) for x in v]
        cols = c["shape"][1]
        return [flat[i:i + cols] for i in range(0, len(flat), cols)]
    return v


def bits(x):
    """Values compared by their bits, so NaN equals NaN and -0 differs from 0."""
    if isinstance(x, float):
        return struct.pack("<d", x)
    if isinstance(x, list):
        return [bits(y) for y in x]
    return x


def check_columns(table, spec, reader):
    check(table.num_rows == len(spec["columns"][0]["values"]), f"{reader}: {table.num_rows} rows")
    for c in spec["columns"]:
        got = table.column(c["name"]).to_pylist()
        want = [decoded(c, v) for v in c["values"]]
        check(bits(got) == bits(want), f"{reader}: column {c['name']} has other values")


def check_pyarrow_alone(path, spec):
    schema = pq.read_schema(path)
    check([f.name for f in schema] == [c["name"] for c in spec["columns"]], f"pyarrow: names {schema.names}")
    for c in spec["columns"]:
        f = schema.field(c["name"])
        check(f.type == storage_type(c), f"pyarrow: {c['name']} is {f.type}, expected {storage_type(c)}")
        check(f.nullable, f"pyarrow: {c['name']} not nullable")
    check_columns(pq.read_table(path), spec, "pyarrow")


def hf_features(spec):
    import datasets
    out = {}
    for c in spec["columns"]:
        kind = c["kind"]
        if kind == "matrix":
            out[c["name"]] = datasets.Array2D(shape=tuple(c["shape"]), dtype="float32")
        elif kind == "list<float32>":
            out[c["name"]] = datasets.Sequence(length=c["length"] if c["length"] > 0 else -1,
                                               feature=datasets.Value("float32"))
        elif kind == "list<string>":
            out[c["name"]] = datasets.Sequence(feature=datasets.Value("string"))
        else:
            out[c["name"]] = datasets.Value(kind)
    return datasets.Features(out)


def check_datasets(path, spec):
    import datasets  # registers the Array2D extension type with pyarrow

    expected = hf_features(spec)
    schema = pq.read_schema(path)
    for name, field in zip(expected.arrow_schema.names, expected.arrow_schema):
        check(schema.field(name) == field, f"pyarrow with datasets: {schema.field(name)}, expected {field}")
    # What datasets' parquet builder takes a file's features from.
    inferred = datasets.Features.from_arrow_schema(schema)
    check(inferred == expected, f"Features.from_arrow_schema: {inferred}, expected {expected}")
    if not spec["columns"][0]["values"]:
        return  # datasets builds no split from a file without rows
    from_parquet = datasets.Dataset.from_parquet(path)
    check(from_parquet.features == expected, f"Dataset.from_parquet: {from_parquet.features}, expected {expected}")
    loaded = datasets.load_dataset("parquet", data_files=path, split="train")
    check(loaded.features == expected, f"load_dataset: {loaded.features}, expected {expected}")
    check_columns(from_parquet.data.table, spec, "Dataset.from_parquet")
    rows = from_parquet.with_format(None)
    for c in spec["columns"]:
        got = rows[c["name"]]
        got = got.to_pylist() if hasattr(got, "to_pylist") else list(got)
        check(bits(got) == bits([decoded(c, v) for v in c["values"]]), f"datasets rows: {c['name']} differs")


def main():
    path, spec_path = sys.argv[1:3]
    with open(spec_path, encoding="utf-8") as f:
        spec = json.load(f)
    check_pyarrow_alone(path, spec)  # before datasets registers its extension types
    check_datasets(path, spec)
    print("\n".join(problems) if problems else "ok")
    sys.exit(1 if problems else 0)


if __name__ == "__main__":
    os.environ.setdefault("HF_HUB_OFFLINE", "1")
    main()
