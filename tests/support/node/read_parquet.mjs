// Reads a Parquet file with hyparquet and writes what it found as JSON, for
// tests/replay/parquet_writer_test.cc to compare with what it wrote.
//
//   node read_parquet.mjs IN.parquet OUT.json
//
// Values that JSON cannot carry exactly travel as text: INT64 as decimal
// strings, FLOAT and DOUBLE as the hex digits of their IEEE bits (so NaN,
// infinities and -0 survive), both in the rows and in the statistics.
import { readFileSync, writeFileSync } from 'node:fs'
import { parquetMetadata, parquetRead, parquetSchema } from 'hyparquet'

const [input, output] = process.argv.slice(2)
if (!input || !output) {
  console.error('usage: node read_parquet.mjs IN.parquet OUT.json')
  process.exit(2)
}

const bytes = readFileSync(input)
const file = bytes.buffer.slice(bytes.byteOffset, bytes.byteOffset + bytes.byteLength)
const metadata = parquetMetadata(file)

const scratch = new DataView(new ArrayBuffer(8))
function bits32(x) {
  scratch.setFloat32(0, x, true)
  return scratch.getUint32(0, true).toString(16).padStart(8, '0')
}
function bits64(x) {
  scratch.setFloat64(0, x, true)
  return scratch.getBigUint64(0, true).toString(16).padStart(16, '0')
}
// One leaf value of physical type `type`, as JSON can hold it exactly.
function leaf(type, v) {
  if (v === undefined || v === null) return null
  if (type === 'FLOAT') return bits32(v)
  if (type === 'DOUBLE') return bits64(v)
  if (typeof v === 'bigint') return v.toString()
  return v
}
function value(type, v) {
  if (v !== null && typeof v === 'object' && typeof v.length === 'number' && typeof v !== 'string') {
    return Array.from(v, (x) => value(type, x))
  }
  return leaf(type, v)
}

const leaves = metadata.schema.filter((e) => e.type !== undefined)
const tree = parquetSchema(metadata)
// The physical type under each top-level column (a LIST's leaf for lists).
function leafType(node) {
  return node.children.length ? leafType(node.children[0]) : node.element.type
}
const columns = tree.children.map((c) => ({ name: c.element.name, type: leafType(c) }))

const rows = await new Promise((resolve, reject) => {
  parquetRead({ file, onComplete: resolve }).catch(reject)
})

const result = {
  version: metadata.version,
  num_rows: metadata.num_rows.toString(),
  created_by: metadata.created_by ?? null,
  key_value_metadata: (metadata.key_value_metadata ?? []).map((kv) => [kv.key, kv.value ?? null]),
  schema: metadata.schema.map((e) => ({
    name: e.name,
    type: e.type ?? null,
    repetition_type: e.repetition_type ?? null,
    num_children: e.num_children ?? null,
    converted_type: e.converted_type ?? null,
    logical_type: e.logical_type?.type ?? null,
  })),
  row_groups: metadata.row_groups.map((g) => ({
    num_rows: g.num_rows.toString(),
    columns: g.columns.map((c, i) => {
      const m = c.meta_data
      const s = m.statistics
      const type = leaves[i].type
      return {
        path_in_schema: m.path_in_schema,
        type: m.type,
        codec: m.codec,
        encodings: m.encodings,
        num_values: m.num_values.toString(),
        statistics: s ? {
          null_count: s.null_count === undefined ? null : s.null_count.toString(),
          min_value: leaf(type, s.min_value),
          max_value: leaf(type, s.max_value),
        } : null,
      }
    }),
  })),
  columns: columns.map((c, i) => ({
    name: c.name,
    values: rows.map((row) => value(c.type, row[i])),
  })),
}
writeFileSync(output, JSON.stringify(result))
