// Reads a Parquet file with arrow-rs's reader (the Rust `parquet` crate,
// built to WebAssembly as parquet-wasm) and writes what it found as JSON, in
// the shape of read_parquet.mjs's `num_rows` and `columns`, plus each
// column's Arrow type (a fixed-size list as list<float32>[N]) and nullability.
//
//   node read_parquet_arrow.mjs IN.parquet OUT.json
//
// INT64 values travel as decimal strings, FLOAT and DOUBLE as the hex digits
// of their IEEE bits.
import { readFileSync, writeFileSync } from 'node:fs'
import { readParquet } from 'parquet-wasm'
import { tableFromIPC } from 'apache-arrow'

const [input, output] = process.argv.slice(2)
if (!input || !output) {
  console.error('usage: node read_parquet_arrow.mjs IN.parquet OUT.json')
  process.exit(2)
}

const table = tableFromIPC(readParquet(new Uint8Array(readFileSync(input))).intoIPCStream())

const scratch = new DataView(new ArrayBuffer(8))
function bits32(x) {
  scratch.setFloat32(0, x, true)
  return scratch.getUint32(0, true).toString(16).padStart(8, '0')
}
function bits64(x) {
  scratch.setFloat64(0, x, true)
  return scratch.getBigUint64(0, true).toString(16).padStart(16, '0')
}
// Arrow's type names, as replay::toString(ParquetType) spells them.
const names = { Int64: 'int64', Int32: 'int32', Float32: 'float32', Float64: 'float64', Bool: 'bool', Utf8: 'string' }
function typeName(type) {
  const s = String(type)
  const fixed = /^FixedSizeList\[(\d+)\]<Float32>$/.exec(s)
  if (fixed) return `list<float32>[${fixed[1]}]`
  return names[s] ?? (s === 'List<Float32>' ? 'list<float32>' : s)
}
function printer(type) {
  const s = String(type)
  if (s === 'Float32') return bits32
  if (s === 'Float64') return bits64
  if (s === 'Int64') return (v) => v.toString()
  if (s.startsWith('List<') || s.startsWith('FixedSizeList[')) {
    const inner = printer(type.children[0].type)
    return (v) => Array.from(v.toArray(), inner)
  }
  return (v) => v
}

const fields = table.schema.fields
const result = {
  num_rows: String(table.numRows),
  types: fields.map((f) => typeName(f.type)),
  nullable: fields.map((f) => f.nullable),
  columns: fields.map((f) => {
    const column = table.getChild(f.name)
    const print = printer(f.type)
    const values = []
    for (let i = 0; i < table.numRows; i++) {
      const v = column.get(i)
      values.push(v === null ? null : print(v))
    }
    return { name: f.name, values }
  }),
}
writeFileSync(output, JSON.stringify(result))
