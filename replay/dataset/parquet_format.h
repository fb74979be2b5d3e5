// Private to replay/dataset/: the pieces of the Parquet format the writer
// (parquet_writer.cc) and its footer (parquet_footer.cc) share: the
// format's enum values, little-endian bytes, Thrift's compact protocol,
// level encoding, column chunk statistics and where each chunk went.
#pragma once

#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstring>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "replay/dataset/parquet_writer.h"

namespace egotwin::replay::parquet {

// Enum values of the Apache Parquet format (parquet.thrift).
constexpr std::int32_t kTypeBoolean = 0, kTypeInt32 = 1, kTypeInt64 = 2, kTypeFloat = 4, kTypeDouble = 5,
                       kTypeByteArray = 6;
constexpr std::int32_t kRequired = 0, kOptional = 1, kRepeated = 2;
constexpr std::int32_t kConvertedUtf8 = 0, kConvertedList = 3;
constexpr std::int32_t kEncodingPlain = 0, kEncodingRle = 3;
constexpr std::int32_t kPageData = 0;
constexpr std::int32_t kCodecUncompressed = 0;
// LogicalType is a union: field 1 is STRING, field 3 is LIST (both empty structs).
constexpr std::int16_t kLogicalString = 1, kLogicalList = 3;

constexpr char kMagic[] = "PAR1";
// Longer strings get no min/max statistics (a reader would keep them whole).
constexpr std::size_t kMaxStatisticsString = 256;

inline void appendLittleEndian(std::string& out, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) out.push_back(static_cast<char>((v >> (8 * i)) & 0xFF));
}

inline std::uint32_t floatBits(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

inline std::uint64_t doubleBits(double v) {
  std::uint64_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

// Thrift's compact protocol, the subset a Parquet footer and page header use
// (Apache Thrift, doc/specs/thrift-compact-protocol.md):
// field headers carry the id as a delta from the previous field of the same
// struct when it is 1..15, integers are zigzag varints, binaries a varint
// length and the bytes, a struct ends with a 0 byte.
class CompactWriter {
 public:
  enum Type : std::uint8_t {
    kTrue = 1,
    kFalse = 2,
    kI16 = 4,
    kI32 = 5,
    kI64 = 6,
    kBinary = 8,
    kList = 9,
    kStruct = 12
  };

  void beginStruct() {
    last_ids_.push_back(last_id_);
    last_id_ = 0;
  }
  void endStruct() {
    out_.push_back(0);
    last_id_ = last_ids_.back();
    last_ids_.pop_back();
  }
  void structField(std::int16_t id) {
    header(id, kStruct);
    beginStruct();
  }
  void i16Field(std::int16_t id, std::int16_t v) {
    header(id, kI16);
    varint(zigzag(v));
  }
  void i32Field(std::int16_t id, std::int32_t v) {
    header(id, kI32);
    varint(zigzag(v));
  }
  void i64Field(std::int16_t id, std::int64_t v) {
    header(id, kI64);
    varint(zigzag(v));
  }
  void binaryField(std::int16_t id, std::string_view v) {
    header(id, kBinary);
    binary(v);
  }
  // Then `size` elements: i32Element, binaryElement, or beginStruct ... endStruct each.
  void listField(std::int16_t id, Type element, std::size_t size) {
    header(id, kList);
    if (size < 15) {
      out_.push_back(static_cast<char>((size << 4) | element));
    } else {
      out_.push_back(static_cast<char>(0xF0 | element));
      varint(size);
    }
  }
  void i32Element(std::int32_t v) { varint(zigzag(v)); }
  void binaryElement(std::string_view v) { binary(v); }

  const std::string& bytes() const { return out_; }

 private:
  void header(std::int16_t id, std::uint8_t type) {
    const int delta = id - last_id_;
    if (delta > 0 && delta <= 15) {
      out_.push_back(static_cast<char>((delta << 4) | type));
    } else {
      out_.push_back(static_cast<char>(type));
      varint(zigzag(id));
    }
    last_id_ = id;
  }
  static std::uint64_t zigzag(std::int64_t v) {
    return (static_cast<std::uint64_t>(v) << 1) ^ static_cast<std::uint64_t>(v >> 63);
  }
  void varint(std::uint64_t v) {
    while (v >= 0x80) {
      out_.push_back(static_cast<char>((v & 0x7F) | 0x80));
      v >>= 7;
    }
    out_.push_back(static_cast<char>(v));
  }
  void binary(std::string_view v) {
    varint(v.size());
    out_.append(v.data(), v.size());
  }

  std::string out_;
  std::int16_t last_id_ = 0;
  std::vector<std::int16_t> last_ids_;
};

// Levels (at most 7 here, so a run's value fits one byte whatever the bit
// width) in the RLE/bit-packed hybrid, as RLE runs only, behind the 4-byte
// length a data page v1 puts first.
std::string encodeLevels(const std::vector<std::uint8_t>& levels);

inline bool isList(ParquetType type) {
  return type == ParquetType::kFloat32List || type == ParquetType::kStringList || type == ParquetType::kFloat64List ||
         type == ParquetType::kInt64List;
}

// How many LIST levels wrap the column's values: 0 flat, 1 a list, 2 a
// matrix, or as many as a nested list's dims.
inline int listDepth(const ParquetColumn& c) {
  if (!isList(c.type)) return 0;
  if (!c.dims.empty()) return static_cast<int>(c.dims.size());
  return c.matrix_rows > 0 ? 2 : 1;
}

// The definition level of a present value: every element on the path is
// optional (one level each), every LIST adds its repeated group (one more).
inline int maxDefinitionLevel(const ParquetColumn& c) { return 1 + 2 * listDepth(c); }

// The physical type (kType*) a column's values are written as.
std::int32_t physicalType(ParquetType type);

// The variant alternative each column type takes (ParquetValue's order).
inline std::size_t alternativeOf(ParquetType type) { return static_cast<std::size_t>(type); }

// Well-formed UTF-8: no overlong forms, surrogates or values past U+10FFFF.
bool isUtf8(std::string_view s);

// Min and max of a column chunk, by the type-defined order the footer's
// column_orders announce: signed for integers, IEEE for floats without NaN,
// unsigned bytewise for strings, false < true.
struct ChunkStatistics {
  bool any = false;  // a value counted (NaNs are not)
  std::int64_t int_min = 0, int_max = 0;
  double float_min = 0, float_max = 0;  // exact for float32 too
  std::string string_min, string_max;
  bool string_too_long = false;

  void addInt(std::int64_t v) {
    if (!any || v < int_min) int_min = v;
    if (!any || v > int_max) int_max = v;
    any = true;
  }
  void addFloat(double v) {
    if (std::isnan(v)) return;
    if (!any || v < float_min) float_min = v;
    if (!any || v > float_max) float_max = v;
    any = true;
  }
  void addString(const std::string& v) {
    if (v.size() > kMaxStatisticsString) string_too_long = true;
    if (string_too_long) return;
    // std::string compares char_traits<char>, which compares as unsigned char.
    if (!any || v < string_min) string_min = v;
    if (!any || v > string_max) string_max = v;
    any = true;
  }
  void clear() { *this = ChunkStatistics(); }
};

// Where a column chunk went and what the footer says about it.
struct ColumnChunkRecord {
  std::uint64_t data_page_offset = 0;
  std::uint64_t size = 0;  // page headers and data
  std::uint64_t num_values = 0;
  bool has_null_count = false;
  bool has_min_max = false;
  std::string min_value, max_value;  // PLAIN bytes of one value
};

// A row group written out: its chunks in schema order.
struct RowGroupRecord {
  std::vector<ColumnChunkRecord> columns;
  std::uint64_t num_rows = 0;
  std::uint64_t file_offset = 0;
  std::uint64_t size = 0;
};

// The chunk's min and max as the statistics fields hold them: one PLAIN value
// (a string's bytes without the length).
void setMinMax(ColumnChunkRecord& record, ParquetType type, const ChunkStatistics& s);

// The footer's FileMetaData (Thrift compact): the schema, the row groups and
// their chunks, the key-value metadata, created_by and the column orders.
std::string fileMetaData(const ParquetSchema& schema, const std::vector<RowGroupRecord>& row_groups,
                         std::uint64_t rows, const ParquetWriteOptions& options);

// One value of Thrift's compact protocol as the reader decodes it: an
// integer (bool, byte, i16, i32, i64), a binary, a list (or set), a map
// (keys and values alternating in `items`), or a struct (fields by id).
struct ThriftValue {
  enum Kind { kInt, kDouble, kBinary, kList, kStruct } kind = kInt;
  std::int64_t integer = 0;
  std::string binary;
  std::vector<ThriftValue> items;
  std::vector<std::pair<std::int16_t, ThriftValue>> fields;

  const ThriftValue* field(std::int16_t id) const {
    for (const auto& [fid, v] : fields)
      if (fid == id) return &v;
    return nullptr;
  }
};

// Decodes one struct at `pos` in `bytes`, moving `pos` past it; throws
// std::runtime_error("...") on truncated or malformed input.
ThriftValue readCompactStruct(std::string_view bytes, std::size_t& pos);

}  // namespace egotwin::replay::parquet
