// Reads the Parquet subset parquet_writer.cc writes (docs/parquet.md): the
// Thrift footer (parquet.thrift field ids below), the schema tree mapped back
// onto ParquetType, then each column chunk's data pages v1, their
// RLE/bit-packed levels (Encodings.md) and PLAIN values, reassembled into
// rows by the repetition and definition levels.
#include "replay/dataset/parquet_reader.h"

#include <nlohmann/json.hpp>

#include <cstring>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "replay/dataset/parquet_format.h"

namespace egotwin::replay {

using parquet::ThriftValue;

namespace {

// A file's bytes and its name, for the errors.
struct Source {
  std::string path;
  std::string bytes;

  [[noreturn]] void fail(const std::string& column, const std::string& what) const {
    throw std::runtime_error(path + (column.empty() ? "" : ": column '" + column + "'") + ": " + what);
  }
};

std::int64_t intOf(const ThriftValue& s, std::int16_t id, std::int64_t fallback) {
  const ThriftValue* v = s.field(id);
  return v ? v->integer : fallback;
}

std::string binaryOf(const ThriftValue& s, std::int16_t id) {
  const ThriftValue* v = s.field(id);
  return v ? v->binary : std::string();
}

const char* codecName(std::int64_t codec) {
  static const char* kNames[] = {"UNCOMPRESSED", "SNAPPY", "GZIP", "LZO", "BROTLI", "LZ4", "ZSTD", "LZ4_RAW"};
  return codec >= 0 && codec < 8 ? kNames[codec] : "unknown";
}

const char* encodingName(std::int64_t e) {
  static const char* kNames[] = {"PLAIN",           "GROUP_VAR_INT",           "PLAIN_DICTIONARY",
                                 "RLE",             "BIT_PACKED",              "DELTA_BINARY_PACKED",
                                 "DELTA_LENGTH_BYTE_ARRAY", "DELTA_BYTE_ARRAY", "RLE_DICTIONARY",
                                 "BYTE_STREAM_SPLIT"};
  return e >= 0 && e < 10 ? kNames[e] : "unknown";
}

// A leaf column: what it is written as and its level bounds.
struct Leaf {
  ParquetColumn column;
  std::int32_t physical = 0;
  int max_def = 0, max_rep = 0;
  int empty_def = 0;  // a list's level for "the list is there and empty"
};

bool isListGroup(const ThriftValue& e) {
  const ThriftValue* logical = e.field(10);
  return intOf(e, 6, -1) == parquet::kConvertedList || (logical && logical->field(parquet::kLogicalList));
}

bool isString(const ThriftValue& e) {
  const ThriftValue* logical = e.field(10);
  return intOf(e, 6, -1) == parquet::kConvertedUtf8 || (logical && logical->field(parquet::kLogicalString));
}

// The scalar type of a leaf element, or a refusal naming it.
ParquetType scalarType(const Source& src, const std::string& column, const ThriftValue& e) {
  const std::int64_t type = intOf(e, 1, -1);
  const bool annotated = e.field(6) || e.field(10);
  switch (type) {
    case parquet::kTypeInt64:
      if (!annotated) return ParquetType::kInt64;
      break;
    case parquet::kTypeInt32:
      if (!annotated) return ParquetType::kInt32;
      break;
    case parquet::kTypeFloat: return ParquetType::kFloat32;
    case parquet::kTypeDouble: return ParquetType::kFloat64;
    case parquet::kTypeBoolean: return ParquetType::kBool;
    case parquet::kTypeByteArray:
      if (isString(e)) return ParquetType::kString;
      break;
    default: break;
  }
  static const char* kNames[] = {"BOOLEAN", "INT32", "INT64", "INT96", "FLOAT", "DOUBLE", "BYTE_ARRAY",
                                 "FIXED_LEN_BYTE_ARRAY"};
  src.fail(column, std::string(type >= 0 && type < 8 ? kNames[type] : "an unknown type") +
                       (annotated ? " with a logical type" : "") +
                       " is not one we read (INT64, INT32, FLOAT, DOUBLE, BOOLEAN, STRING)");
}

// Walks one top-level field of the schema list from `i`, moving past it.
Leaf readField(const Source& src, const std::vector<ThriftValue>& elements, std::size_t& i) {
  Leaf leaf;
  leaf.column.name = binaryOf(elements[i], 4);
  const std::string& name = leaf.column.name;
  auto take = [&](bool leaf_expected) -> const ThriftValue& {
    if (i >= elements.size()) src.fail(name, "schema cut short");
    const ThriftValue& e = elements[i++];
    const std::int64_t repetition = intOf(e, 3, parquet::kRequired);
    if (repetition != parquet::kRequired) ++leaf.max_def;
    if (repetition == parquet::kRepeated) ++leaf.max_rep;
    const bool is_leaf = e.field(1) != nullptr;
    if (is_leaf != leaf_expected || (!is_leaf && intOf(e, 5, 0) != 1))
      src.fail(name, "a nested type other than a three-level LIST (element '" + binaryOf(e, 4) + "')");
    return e;
  };
  const ThriftValue& top = elements[i];
  if (top.field(1)) {  // a flat column
    take(true);
    if (intOf(top, 3, 0) == parquet::kRepeated) src.fail(name, "a repeated field outside a LIST");
    leaf.column.type = scalarType(src, name, top);
    leaf.physical = static_cast<std::int32_t>(intOf(top, 1, 0));
    return leaf;
  }
  int depth = 0;
  const ThriftValue* element = nullptr;
  for (;;) {
    const ThriftValue& group = take(false);
    if (!isListGroup(group))
      src.fail(name, "a group that is not a LIST (a struct or map): we read flat columns and LISTs");
    if (depth == 0) leaf.empty_def = leaf.max_def;
    const ThriftValue& repeated = take(false);
    if (intOf(repeated, 3, 0) != parquet::kRepeated) src.fail(name, "a LIST without its repeated group");
    ++depth;
    if (i < elements.size() && elements[i].field(1)) {
      element = &take(true);
      break;
    }
    if (depth == 2) src.fail(name, "lists nested more than two deep");
  }
  const ParquetType inner = scalarType(src, name, *element);
  if (inner == ParquetType::kString && depth == 1) {
    leaf.column.type = ParquetType::kStringList;
  } else if (inner == ParquetType::kFloat32) {
    leaf.column.type = ParquetType::kFloat32List;
    if (depth == 2) leaf.column.matrix_rows = -1;  // its shape from the huggingface key
  } else {
    src.fail(name, std::string("a list of ") + toString(inner) + ": we read lists of float32 and of strings");
  }
  leaf.physical = static_cast<std::int32_t>(intOf(*element, 1, 0));
  return leaf;
}

// Fixed lengths and matrix shapes from the "huggingface" key
// (huggingfaceFeatures() writes them; so does HF datasets).
void applyFeatures(const Source& src, const std::vector<std::pair<std::string, std::string>>& metadata,
                   std::vector<Leaf>& leaves) {
  nlohmann::json features;
  for (const auto& [key, value] : metadata) {
    if (key != "huggingface") continue;
    try {
      features = nlohmann::json::parse(value).at("info").at("features");
    } catch (const nlohmann::json::exception& e) {
      src.fail("", std::string("key-value entry 'huggingface' is not the features JSON datasets writes: ") + e.what());
    }
  }
  for (auto& leaf : leaves) {
    auto& c = leaf.column;
    const nlohmann::json* f = features.is_object() && features.contains(c.name) ? &features[c.name] : nullptr;
    const std::string kind = f && f->is_object() ? f->value("_type", "") : "";
    if (c.matrix_rows < 0) {
      if (kind != "Array2D" || !f->contains("shape") || (*f)["shape"].size() != 2)
        src.fail(c.name, "a list of lists with no Array2D shape in the huggingface key");
      c.matrix_rows = (*f)["shape"][0].get<int>();
      c.list_length = c.matrix_rows * (*f)["shape"][1].get<int>();
      if (c.matrix_rows <= 0 || c.list_length <= 0) src.fail(c.name, "an Array2D shape that is not positive");
    } else if (c.type == ParquetType::kFloat32List && (kind == "Sequence" || kind == "List")) {
      c.list_length = std::max(0, f->value("length", 0));
    }
  }
}

// Levels of a data page v1: a 4-byte length, then the RLE/bit-packed hybrid
// with the bit width of `max_level`.
std::vector<std::uint8_t> decodeLevels(const Source& src, const std::string& column, std::string_view page,
                                       std::size_t& pos, int max_level, std::size_t n) {
  int width = 0;
  while ((1 << width) <= max_level) ++width;
  if (page.size() - pos < 4) src.fail(column, "a page cut short in its levels");
  std::uint32_t length;
  std::memcpy(&length, page.data() + pos, 4);  // little-endian, as the machines we build for
  pos += 4;
  if (length > page.size() - pos) src.fail(column, "levels past the end of their page");
  const std::string_view runs = page.substr(pos, length);
  pos += length;
  std::vector<std::uint8_t> out;
  std::size_t p = 0;
  while (out.size() < n) {
    std::uint64_t header = 0;
    for (int shift = 0;; shift += 7) {
      if (p >= runs.size() || shift > 63) src.fail(column, "levels cut short");
      const auto b = static_cast<std::uint8_t>(runs[p++]);
      header |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if (!(b & 0x80)) break;
    }
    if (header & 1) {  // bit-packed: (header >> 1) groups of 8 values, LSB first
      const std::size_t values = (header >> 1) * 8;
      const std::size_t bytes = (header >> 1) * static_cast<std::size_t>(width);
      if (bytes > runs.size() - p) src.fail(column, "bit-packed levels cut short");
      for (std::size_t v = 0; v < values && out.size() < n; ++v) {
        unsigned level = 0;
        for (int b = 0; b < width; ++b) {
          const std::size_t bit = v * width + b;
          level |= ((static_cast<std::uint8_t>(runs[p + bit / 8]) >> (bit % 8)) & 1u) << b;
        }
        out.push_back(static_cast<std::uint8_t>(level));
      }
      p += bytes;
    } else {  // a run: its length, then the value in ceil(width / 8) bytes
      const std::size_t count = header >> 1;
      if (p >= runs.size()) src.fail(column, "an RLE run cut short");
      const auto level = static_cast<std::uint8_t>(runs[p]);
      p += static_cast<std::size_t>((width + 7) / 8);
      out.insert(out.end(), std::min(count, n - out.size()), level);
    }
  }
  for (auto level : out)
    if (level > max_level) src.fail(column, "a level past its maximum");
  return out;
}

// A chunk's decoded leaf values and levels, all its pages together.
struct ChunkData {
  std::vector<std::uint8_t> rep, def;
  std::vector<std::int64_t> ints;  // INT64, INT32, BOOLEAN
  std::vector<float> floats;
  std::vector<double> doubles;
  std::vector<std::string> strings;
};

// `n` PLAIN values of the leaf's physical type.
void decodePlain(const Source& src, const Leaf& leaf, std::string_view v, std::size_t n, ChunkData& out) {
  const std::string& name = leaf.column.name;
  auto need = [&](std::size_t bytes) {
    if (bytes > v.size()) src.fail(name, "PLAIN values cut short");
  };
  auto fixed = [&](std::size_t size, auto store) {
    need(n * size);
    for (std::size_t k = 0; k < n; ++k) store(v.data() + k * size);
  };
  switch (leaf.physical) {
    case parquet::kTypeInt64:
      fixed(8, [&](const char* p) { out.ints.push_back(0), std::memcpy(&out.ints.back(), p, 8); });
      return;
    case parquet::kTypeInt32:
      fixed(4, [&](const char* p) {
        std::int32_t x;
        std::memcpy(&x, p, 4);
        out.ints.push_back(x);
      });
      return;
    case parquet::kTypeFloat:
      fixed(4, [&](const char* p) { out.floats.push_back(0), std::memcpy(&out.floats.back(), p, 4); });
      return;
    case parquet::kTypeDouble:
      fixed(8, [&](const char* p) { out.doubles.push_back(0), std::memcpy(&out.doubles.back(), p, 8); });
      return;
    case parquet::kTypeBoolean:
      need((n + 7) / 8);
      for (std::size_t k = 0; k < n; ++k) out.ints.push_back((static_cast<std::uint8_t>(v[k / 8]) >> (k % 8)) & 1);
      return;
    default: break;
  }
  std::size_t p = 0;  // BYTE_ARRAY: a 4-byte length, then the bytes
  for (std::size_t k = 0; k < n; ++k) {
    need(p + 4);
    std::uint32_t length;
    std::memcpy(&length, v.data() + p, 4);
    need(p + 4 + static_cast<std::size_t>(length));
    out.strings.emplace_back(v.substr(p + 4, length));
    p += 4 + length;
    if (!parquet::isUtf8(out.strings.back())) src.fail(name, "a STRING value that is not UTF-8");
  }
}

// Reads the pages of one column chunk.
ChunkData readChunk(const Source& src, const Leaf& leaf, const ThriftValue& chunk) {
  const std::string& name = leaf.column.name;
  if (chunk.field(1)) src.fail(name, "a column chunk in another file ('" + binaryOf(chunk, 1) + "')");
  const ThriftValue* meta = chunk.field(3);
  if (!meta) src.fail(name, "a column chunk without its metadata");
  const std::int64_t codec = intOf(*meta, 4, 0);
  if (codec != parquet::kCodecUncompressed)
    src.fail(name, std::string("compression codec ") + codecName(codec) + ": we read UNCOMPRESSED only");
  if (meta->field(11)) src.fail(name, "dictionary encoding (a dictionary page): we read PLAIN only");
  if (intOf(*meta, 1, -1) != leaf.physical) src.fail(name, "a chunk whose type differs from the schema's");
  const auto start = static_cast<std::uint64_t>(intOf(*meta, 9, -1));
  const auto size = static_cast<std::uint64_t>(intOf(*meta, 7, -1));
  if (start < 4 || start > src.bytes.size() || size > src.bytes.size() - start)
    src.fail(name, "a column chunk outside the file");
  const std::string_view bytes = std::string_view(src.bytes).substr(0, start + size);
  const auto values = static_cast<std::uint64_t>(intOf(*meta, 5, 0));
  ChunkData out;
  std::size_t pos = start;
  for (std::uint64_t read = 0; read < values;) {
    ThriftValue header;
    try {
      header = parquet::readCompactStruct(bytes, pos);
    } catch (const std::runtime_error& e) {
      src.fail(name, std::string("a page header: ") + e.what());
    }
    const std::int64_t type = intOf(header, 1, -1);
    if (type == 2) src.fail(name, "dictionary encoding (a dictionary page): we read PLAIN only");
    if (type == 3) src.fail(name, "a data page v2: we read data pages v1 only");
    const ThriftValue* data = header.field(5);
    if (type != parquet::kPageData || !data) src.fail(name, "a page of type " + std::to_string(type));
    const std::int64_t page_size = intOf(header, 3, -1);
    if (page_size < 0 || page_size != intOf(header, 2, -1) || static_cast<std::size_t>(page_size) > bytes.size() - pos)
      src.fail(name, "a page whose size is wrong or past its chunk");
    const std::string_view page = bytes.substr(pos, static_cast<std::size_t>(page_size));
    pos += static_cast<std::size_t>(page_size);
    const auto n = static_cast<std::size_t>(intOf(*data, 1, 0));
    if (n == 0 || n > values - read) src.fail(name, "a page with a wrong value count");
    const std::int64_t encoding = intOf(*data, 2, -1);
    if (encoding != parquet::kEncodingPlain)
      src.fail(name, std::string("value encoding ") + encodingName(encoding) + ": we read PLAIN only");
    for (std::int16_t id : {3, 4})
      if (((id == 3 && leaf.max_def > 0) || (id == 4 && leaf.max_rep > 0)) &&
          intOf(*data, id, -1) != parquet::kEncodingRle)
        src.fail(name, std::string("level encoding ") + encodingName(intOf(*data, id, -1)) + ": we read RLE only");
    std::size_t p = 0;
    std::vector<std::uint8_t> rep(n, 0), def(n, static_cast<std::uint8_t>(leaf.max_def));
    if (leaf.max_rep > 0) rep = decodeLevels(src, name, page, p, leaf.max_rep, n);
    if (leaf.max_def > 0) def = decodeLevels(src, name, page, p, leaf.max_def, n);
    std::size_t present = 0;
    for (auto d : def) present += d == leaf.max_def;
    decodePlain(src, leaf, page.substr(p), present, out);
    out.rep.insert(out.rep.end(), rep.begin(), rep.end());
    out.def.insert(out.def.end(), def.begin(), def.end());
    read += n;
  }
  return out;
}

// Rows of one chunk from its levels: repetition 0 starts a row; a value is
// there where the definition level is the maximum; a list's empty_def marks
// an empty list; any other level is a null, which our columns never hold.
std::size_t assemble(const Source& src, const Leaf& leaf, ChunkData& d, std::vector<ParquetValue>& out) {
  const auto& c = leaf.column;
  const std::size_t before = out.size();
  auto null = [&](std::size_t i) {
    src.fail(c.name, "a null at level pair " + std::to_string(i) + ": we read no nulls");
  };
  if (!parquet::isList(c.type)) {
    for (std::size_t i = 0; i < d.def.size(); ++i)
      if (d.def[i] != leaf.max_def) null(i);
    std::size_t k = 0;
    for (std::size_t i = 0; i < d.def.size(); ++i, ++k) {
      switch (c.type) {
        case ParquetType::kInt64: out.emplace_back(d.ints[k]); break;
        case ParquetType::kInt32: out.emplace_back(static_cast<std::int32_t>(d.ints[k])); break;
        case ParquetType::kFloat32: out.emplace_back(d.floats[k]); break;
        case ParquetType::kFloat64: out.emplace_back(d.doubles[k]); break;
        case ParquetType::kBool: out.emplace_back(d.ints[k] != 0); break;
        default: out.emplace_back(std::move(d.strings[k])); break;
      }
    }
    return out.size() - before;
  }
  const bool strings = c.type == ParquetType::kStringList;
  std::vector<float> floats;
  std::vector<std::string> texts;
  std::size_t k = 0, inner = 0, inner_size = 0;  // matrices: inner lists in the row, values in the last
  const std::size_t cols = c.matrix_rows > 0 ? static_cast<std::size_t>(c.list_length / c.matrix_rows) : 0;
  auto finishRow = [&]() {
    const std::size_t n = strings ? texts.size() : floats.size();
    if (c.list_length > 0 && n != static_cast<std::size_t>(c.list_length))
      src.fail(c.name, "row " + std::to_string(out.size()) + " holds " + std::to_string(n) +
                           " values; the huggingface key declares " + std::to_string(c.list_length));
    if (cols > 0 && (inner != static_cast<std::size_t>(c.matrix_rows) || inner_size != cols))
      src.fail(c.name, "row " + std::to_string(out.size()) + " is not a [" + std::to_string(c.matrix_rows) + ", " +
                           std::to_string(cols) + "] matrix");
    if (strings)
      out.emplace_back(std::move(texts));
    else
      out.emplace_back(std::move(floats));
    texts.clear();
    floats.clear();
    inner = inner_size = 0;
  };
  for (std::size_t i = 0; i < d.def.size(); ++i) {
    if (d.rep[i] == 0 && i > 0) finishRow();
    if (i == 0 && d.rep[i] != 0) src.fail(c.name, "a chunk that starts inside a row");
    if (d.def[i] == leaf.empty_def && d.rep[i] == 0 && cols == 0) continue;  // an empty list
    if (d.def[i] != leaf.max_def) null(i);
    if (cols > 0 && d.rep[i] < 2) {
      if (inner > 0 && inner_size != cols) src.fail(c.name, "a matrix row of another width");
      ++inner;
      inner_size = 0;
    }
    ++inner_size;
    if (strings)
      texts.push_back(std::move(d.strings[k++]));
    else
      floats.push_back(d.floats[k++]);
  }
  if (!d.def.empty()) finishRow();
  return out.size() - before;
}

std::string readWhole(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw std::runtime_error("cannot read " + path);
  std::ostringstream s;
  s << in.rdbuf();
  return s.str();
}

// The FileMetaData behind the trailing length and magic.
ThriftValue readFooter(const Source& src) {
  const std::string& b = src.bytes;
  if (b.size() < 12 || b.compare(0, 4, parquet::kMagic) != 0 || b.compare(b.size() - 4, 4, parquet::kMagic) != 0)
    src.fail("", "not a Parquet file (no PAR1 at both ends)");
  std::uint32_t length;
  std::memcpy(&length, b.data() + b.size() - 8, 4);
  if (length > b.size() - 12) src.fail("", "a footer length past the file");
  std::size_t pos = b.size() - 8 - length;
  try {
    return parquet::readCompactStruct(std::string_view(b).substr(0, b.size() - 8), pos);
  } catch (const std::runtime_error& e) {
    src.fail("", std::string("the footer: ") + e.what());
  }
}

}  // namespace

std::vector<ParquetValue> ParquetTable::row(std::size_t r) const {
  std::vector<ParquetValue> out;
  for (const auto& c : columns) out.push_back(c.at(r));
  return out;
}

ParquetWriteOptions ParquetTable::writeOptions() const {
  ParquetWriteOptions o;
  o.metadata = metadata;
  o.created_by = created_by;
  o.row_group_rows = row_group_rows.size() > 1 ? row_group_rows.front() : 0;
  return o;
}

ParquetTable readParquet(const std::string& path) {
  const Source src{path, readWhole(path)};
  const ThriftValue meta = readFooter(src);
  ParquetTable table;
  table.created_by = binaryOf(meta, 6);
  if (const ThriftValue* kv = meta.field(5))
    for (const auto& entry : kv->items)
      if (binaryOf(entry, 1) != "ARROW:schema") table.metadata.emplace_back(binaryOf(entry, 1), binaryOf(entry, 2));
  const ThriftValue* schema = meta.field(2);
  if (!schema || schema->items.empty()) src.fail("", "a footer without a schema");
  const auto& elements = schema->items;
  const auto fields = static_cast<std::size_t>(intOf(elements[0], 5, 0));
  std::vector<Leaf> leaves;
  std::size_t i = 1;
  for (std::size_t f = 0; f < fields; ++f) leaves.push_back(readField(src, elements, i));
  if (i != elements.size()) src.fail("", "schema elements past the root's children");
  applyFeatures(src, table.metadata, leaves);
  for (const auto& leaf : leaves) {
    try {
      auto& c = leaf.column;
      if (c.matrix_rows > 0)
        table.schema.addFloat32Matrix(c.name, c.matrix_rows, c.list_length / c.matrix_rows);
      else if (c.type == ParquetType::kFloat32List)
        table.schema.addFloat32List(c.name, c.list_length);
      else
        table.schema.addColumn(c.name, c.type);
    } catch (const std::invalid_argument& e) {
      src.fail(leaf.column.name, e.what());
    }
  }
  table.columns.resize(leaves.size());
  if (const ThriftValue* groups = meta.field(4)) {
    for (const auto& group : groups->items) {
      const auto rows = static_cast<std::size_t>(intOf(group, 3, 0));
      const ThriftValue* chunks = group.field(1);
      if (!chunks || chunks->items.size() != leaves.size())
        src.fail("", "row group " + std::to_string(table.row_group_rows.size()) + " has another column count");
      for (std::size_t c = 0; c < leaves.size(); ++c) {
        ChunkData data = readChunk(src, leaves[c], chunks->items[c]);
        if (assemble(src, leaves[c], data, table.columns[c]) != rows)
          src.fail(leaves[c].column.name, "row group " + std::to_string(table.row_group_rows.size()) +
                                              ": a chunk whose row count differs from the group's " +
                                              std::to_string(rows));
      }
      table.row_group_rows.push_back(rows);
    }
  }
  if (static_cast<std::int64_t>(table.rows()) != intOf(meta, 3, -1))
    src.fail("", "num_rows differs from the rows in the row groups");
  return table;
}

}  // namespace egotwin::replay
