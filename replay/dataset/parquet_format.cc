#include "replay/dataset/parquet_format.h"

#include <stdexcept>

namespace egotwin::replay::parquet {

std::string encodeLevels(const std::vector<std::uint8_t>& levels) {
  std::string runs;
  for (std::size_t i = 0; i < levels.size();) {
    std::size_t j = i;
    while (j < levels.size() && levels[j] == levels[i]) ++j;
    for (std::uint64_t header = static_cast<std::uint64_t>(j - i) << 1;; header >>= 7) {
      if (header < 0x80) {
        runs.push_back(static_cast<char>(header));
        break;
      }
      runs.push_back(static_cast<char>((header & 0x7F) | 0x80));
    }
    runs.push_back(static_cast<char>(levels[i]));  // ceil(1 / 8) = 1 byte per run value
    i = j;
  }
  std::string out;
  appendLittleEndian(out, runs.size(), 4);
  return out + runs;
}

std::int32_t physicalType(ParquetType type) {
  switch (type) {
    case ParquetType::kInt64: return kTypeInt64;
    case ParquetType::kInt32: return kTypeInt32;
    case ParquetType::kFloat32: return kTypeFloat;
    case ParquetType::kFloat64: return kTypeDouble;
    case ParquetType::kBool: return kTypeBoolean;
    case ParquetType::kString: return kTypeByteArray;
    case ParquetType::kFloat32List: return kTypeFloat;
    case ParquetType::kStringList: return kTypeByteArray;
    case ParquetType::kFloat64List: return kTypeDouble;
    case ParquetType::kInt64List: return kTypeInt64;
  }
  return kTypeInt64;
}

bool isUtf8(std::string_view s) {
  std::size_t i = 0;
  while (i < s.size()) {
    const auto c = static_cast<unsigned char>(s[i]);
    int extra;
    std::uint32_t cp;
    if (c < 0x80) {
      ++i;
      continue;
    } else if ((c & 0xE0) == 0xC0) {
      extra = 1, cp = c & 0x1F;
    } else if ((c & 0xF0) == 0xE0) {
      extra = 2, cp = c & 0x0F;
    } else if ((c & 0xF8) == 0xF0) {
      extra = 3, cp = c & 0x07;
    } else {
      return false;
    }
    if (i + extra >= s.size()) return false;  // cut short
    for (int k = 1; k <= extra; ++k) {
      const auto d = static_cast<unsigned char>(s[i + k]);
      if ((d & 0xC0) != 0x80) return false;
      cp = (cp << 6) | (d & 0x3F);
    }
    static constexpr std::uint32_t kSmallest[] = {0, 0x80, 0x800, 0x10000};
    if (cp < kSmallest[extra] || cp > 0x10FFFF || (cp >= 0xD800 && cp <= 0xDFFF)) return false;
    i += extra + 1;
  }
  return true;
}

void setMinMax(ColumnChunkRecord& record, ParquetType type, const ChunkStatistics& s) {
  if (!s.any || (type == ParquetType::kString && s.string_too_long)) return;
  record.has_min_max = true;
  auto& lo = record.min_value;
  auto& hi = record.max_value;
  switch (type) {
    case ParquetType::kInt64:
    case ParquetType::kInt64List:
      appendLittleEndian(lo, static_cast<std::uint64_t>(s.int_min), 8);
      appendLittleEndian(hi, static_cast<std::uint64_t>(s.int_max), 8);
      break;
    case ParquetType::kInt32:
      appendLittleEndian(lo, static_cast<std::uint32_t>(s.int_min), 4);
      appendLittleEndian(hi, static_cast<std::uint32_t>(s.int_max), 4);
      break;
    case ParquetType::kBool:
      lo.push_back(static_cast<char>(s.int_min));
      hi.push_back(static_cast<char>(s.int_max));
      break;
    case ParquetType::kFloat32:
    case ParquetType::kFloat32List:
      // The format asks for -0 as a zero minimum and +0 as a zero maximum.
      appendLittleEndian(lo, floatBits(s.float_min == 0 ? -0.0f : static_cast<float>(s.float_min)), 4);
      appendLittleEndian(hi, floatBits(s.float_max == 0 ? 0.0f : static_cast<float>(s.float_max)), 4);
      break;
    case ParquetType::kFloat64:
    case ParquetType::kFloat64List:
      appendLittleEndian(lo, doubleBits(s.float_min == 0 ? -0.0 : s.float_min), 8);
      appendLittleEndian(hi, doubleBits(s.float_max == 0 ? 0.0 : s.float_max), 8);
      break;
    case ParquetType::kString:
    case ParquetType::kStringList:
      lo = s.string_min;
      hi = s.string_max;
      break;
  }
}

namespace {

// Reads the compact protocol (thrift-compact-protocol.md): the writer's
// CompactWriter in reverse, plus the types our footers never hold (double,
// set, map), so that other writers' fields can be passed over.
class CompactReader {
 public:
  CompactReader(std::string_view bytes, std::size_t& pos) : bytes_(bytes), pos_(pos) {}

  ThriftValue readStruct(int depth) {
    if (depth > 32) throw std::runtime_error("thrift: nested too deep");
    ThriftValue out;
    out.kind = ThriftValue::kStruct;
    std::int16_t last = 0;
    for (;;) {
      const std::uint8_t header = byte();
      if (header == 0) return out;
      const std::uint8_t type = header & 0x0F;
      const int delta = header >> 4;
      const auto id = static_cast<std::int16_t>(delta ? last + delta : zigzag(varint()));
      last = id;
      ThriftValue v;
      if (type == 1 || type == 2) {
        v.integer = type == 1;  // a bool field's value is its type
      } else {
        v = read(type, depth);
      }
      out.fields.emplace_back(id, std::move(v));
    }
  }

 private:
  ThriftValue read(std::uint8_t type, int depth) {
    ThriftValue v;
    switch (type) {
      case 1:
      case 2:
      case 3: v.integer = static_cast<std::int8_t>(byte()); return v;  // bool (in a list) or byte
      case 4:
      case 5:
      case 6: v.integer = zigzag(varint()); return v;
      case 7:
        v.kind = ThriftValue::kDouble;
        need(8);
        pos_ += 8;
        return v;
      case 8: {
        v.kind = ThriftValue::kBinary;
        const std::uint64_t n = varint();
        need(n);
        v.binary.assign(bytes_.substr(pos_, n));
        pos_ += n;
        return v;
      }
      case 9:
      case 10: {  // list, set
        v.kind = ThriftValue::kList;
        const std::uint8_t header = byte();
        std::uint64_t n = header >> 4;
        if (n == 15) n = varint();
        need(n);  // at least a byte each: no size past the input
        for (std::uint64_t i = 0; i < n; ++i) v.items.push_back(read(header & 0x0F, depth + 1));
        return v;
      }
      case 11: {  // map
        v.kind = ThriftValue::kList;
        const std::uint64_t n = varint();
        if (n == 0) return v;
        const std::uint8_t types = byte();
        need(n);
        for (std::uint64_t i = 0; i < n; ++i) {
          v.items.push_back(read(types >> 4, depth + 1));
          v.items.push_back(read(types & 0x0F, depth + 1));
        }
        return v;
      }
      case 12: return readStruct(depth + 1);
      default: throw std::runtime_error("thrift: unknown type " + std::to_string(type));
    }
  }
  void need(std::uint64_t n) {
    if (n > bytes_.size() - pos_) throw std::runtime_error("thrift: cut short");
  }
  std::uint8_t byte() {
    need(1);
    return static_cast<std::uint8_t>(bytes_[pos_++]);
  }
  std::uint64_t varint() {
    std::uint64_t v = 0;
    for (int shift = 0; shift < 64; shift += 7) {
      const std::uint8_t b = byte();
      v |= static_cast<std::uint64_t>(b & 0x7F) << shift;
      if (!(b & 0x80)) return v;
    }
    throw std::runtime_error("thrift: varint too long");
  }
  static std::int64_t zigzag(std::uint64_t v) {
    return static_cast<std::int64_t>(v >> 1) ^ -static_cast<std::int64_t>(v & 1);
  }

  std::string_view bytes_;
  std::size_t& pos_;
};

}  // namespace

ThriftValue readCompactStruct(std::string_view bytes, std::size_t& pos) {
  if (pos > bytes.size()) throw std::runtime_error("thrift: cut short");
  return CompactReader(bytes, pos).readStruct(0);
}

}  // namespace egotwin::replay::parquet
