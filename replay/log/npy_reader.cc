#include "replay/log/npy_reader.h"

#include <zlib.h>

#include <cctype>
#include <cstdint>
#include <cstring>
#include <fstream>
#include <iterator>
#include <limits>
#include <map>

#include "replay/log/teleop_log.h"

namespace egotwin::replay::npy {

namespace {

std::string readAll(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LogError(path, 0, "cannot open the file");
  return std::string(std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>());
}

std::uint32_t le16(std::string_view b, std::size_t at) {
  return static_cast<std::uint8_t>(b[at]) | static_cast<std::uint32_t>(static_cast<std::uint8_t>(b[at + 1])) << 8;
}
std::uint32_t le32(std::string_view b, std::size_t at) { return le16(b, at) | le16(b, at + 2) << 16; }
std::uint64_t le64(std::string_view b, std::size_t at) {
  return le32(b, at) | static_cast<std::uint64_t>(le32(b, at + 4)) << 32;
}

// The header is a Python dict literal of three keys; this reads exactly
// what numpy.lib.format writes: 'key': value pairs whose values are a
// quoted string, True / False or a tuple of integers.
class HeaderParser {
 public:
  HeaderParser(std::string_view text, const std::string& name) : s_(text), name_(name) {}

  std::map<std::string, std::string> dict() {
    std::map<std::string, std::string> out;
    expect('{');
    for (;;) {
      skipBlanks();
      if (peek() == '}') break;
      const std::string key = quoted();
      expect(':');
      skipBlanks();
      std::string value;
      if (peek() == '\'' || peek() == '"') value = "'" + quoted() + "'";
      else if (peek() == '(') value = tuple();
      else value = word();
      out[key] = value;
      skipBlanks();
      if (peek() == ',') ++at_;
      else if (peek() != '}') fail("expected ',' or '}' after the value of '" + key + "'");
    }
    return out;
  }

 private:
  char peek() const { return at_ < s_.size() ? s_[at_] : '\0'; }
  void skipBlanks() {
    while (at_ < s_.size() && std::isspace(static_cast<unsigned char>(s_[at_]))) ++at_;
  }
  void expect(char c) {
    skipBlanks();
    if (peek() != c) fail(std::string("expected '") + c + "'");
    ++at_;
  }
  std::string quoted() {
    skipBlanks();
    const char q = peek();
    if (q != '\'' && q != '"') fail("expected a quoted key or string");
    const std::size_t end = s_.find(q, at_ + 1);
    if (end == std::string_view::npos) fail("a quoted string has no closing quote");
    std::string v(s_.substr(at_ + 1, end - at_ - 1));
    at_ = end + 1;
    return v;
  }
  std::string tuple() {
    const std::size_t end = s_.find(')', at_);
    if (end == std::string_view::npos) fail("the shape tuple has no closing ')'");
    std::string v(s_.substr(at_, end - at_ + 1));
    at_ = end + 1;
    return v;
  }
  std::string word() {
    const std::size_t start = at_;
    while (at_ < s_.size() && std::isalnum(static_cast<unsigned char>(s_[at_]))) ++at_;
    if (start == at_) fail("expected a value");
    return std::string(s_.substr(start, at_ - start));
  }
  [[noreturn]] void fail(const std::string& what) const {
    throw LogError(name_, 0, "not a NumPy .npy header (" + what + " at character " + std::to_string(at_) +
                                 " of '" + std::string(s_) + "')");
  }

  std::string_view s_;
  const std::string& name_;
  std::size_t at_ = 0;
};

std::vector<std::size_t> parseShape(const std::string& tuple, const std::string& name) {
  std::vector<std::size_t> shape;
  std::size_t i = 1;  // after '('
  while (i < tuple.size()) {
    while (i < tuple.size() && (tuple[i] == ' ' || tuple[i] == ',')) ++i;
    if (i >= tuple.size() || tuple[i] == ')') break;
    if (!std::isdigit(static_cast<unsigned char>(tuple[i])))
      throw LogError(name, 0, "the header's shape " + tuple + " is not a tuple of non-negative integers");
    std::size_t v = 0;
    while (i < tuple.size() && std::isdigit(static_cast<unsigned char>(tuple[i]))) {
      if (v > std::numeric_limits<std::size_t>::max() / 16)
        throw LogError(name, 0, "the header's shape " + tuple + " is too large");
      v = v * 10 + static_cast<std::size_t>(tuple[i++] - '0');
    }
    shape.push_back(v);
  }
  return shape;
}

std::string shapeText(const std::vector<std::size_t>& shape) {
  std::string s = "(";
  for (std::size_t i = 0; i < shape.size(); ++i) s += (i ? ", " : "") + std::to_string(shape[i]);
  return s + (shape.size() == 1 ? ",)" : ")");
}

// One entry of a zip archive's central directory.
struct ZipEntry {
  std::string name;
  std::uint16_t method = 0;
  std::uint32_t crc = 0;
  std::uint64_t compressed = 0, size = 0, local_offset = 0;
};

std::vector<ZipEntry> centralDirectory(std::string_view b, const std::string& path) {
  // The end-of-central-directory record: 22 bytes and a comment of up to 64 KiB.
  if (b.size() < 22) throw LogError(path, 0, "not a .npz (zip) archive: " + std::to_string(b.size()) + " bytes");
  std::size_t eocd = std::string_view::npos;
  const std::size_t lowest = b.size() > 22 + 65535 ? b.size() - 22 - 65535 : 0;
  for (std::size_t at = b.size() - 22 + 1; at-- > lowest;)
    if (le32(b, at) == 0x06054b50) {
      eocd = at;
      break;
    }
  if (eocd == std::string_view::npos)
    throw LogError(path, 0, "not a .npz (zip) archive: no end-of-central-directory record (truncated?)");
  std::uint64_t count = le16(b, eocd + 10);
  std::uint64_t offset = le32(b, eocd + 16);
  // Zip64 (NumPy writes its members with force_zip64): the locator before
  // the record points at the zip64 end record holding the real values.
  if ((offset == 0xFFFFFFFFu || count == 0xFFFF) && eocd >= 20 && le32(b, eocd - 20) == 0x07064b50) {
    const std::uint64_t z = le64(b, eocd - 20 + 8);
    if (z + 56 > b.size() || le32(b, z) != 0x06064b50)
      throw LogError(path, 0, "a zip64 end-of-central-directory record is missing or truncated");
    count = le64(b, z + 32);
    offset = le64(b, z + 48);
  }
  std::vector<ZipEntry> entries;
  std::uint64_t at = offset;
  for (std::uint64_t i = 0; i < count; ++i) {
    if (at + 46 > b.size() || le32(b, at) != 0x02014b50)
      throw LogError(path, 0, "the zip central directory is truncated or damaged (entry " + std::to_string(i) + ")");
    ZipEntry e;
    e.method = static_cast<std::uint16_t>(le16(b, at + 10));
    e.crc = le32(b, at + 16);
    e.compressed = le32(b, at + 20);
    e.size = le32(b, at + 24);
    const std::size_t name_len = le16(b, at + 28), extra_len = le16(b, at + 30), comment_len = le16(b, at + 32);
    e.local_offset = le32(b, at + 42);
    if (at + 46 + name_len + extra_len > b.size()) throw LogError(path, 0, "the zip central directory is truncated");
    e.name = std::string(b.substr(at + 46, name_len));
    // The zip64 extra field holds, in this order, whichever of size,
    // compressed size and offset are 0xFFFFFFFF above.
    for (std::size_t x = at + 46 + name_len; x + 4 <= at + 46 + name_len + extra_len;) {
      const std::uint32_t id = le16(b, x), len = le16(b, x + 2);
      if (id == 0x0001) {
        std::size_t v = x + 4;
        for (std::uint64_t* field : {&e.size, &e.compressed, &e.local_offset})
          if (*field == 0xFFFFFFFFu && v + 8 <= x + 4 + len) *field = le64(b, v), v += 8;
      }
      x += 4 + len;
    }
    entries.push_back(e);
    at += 46 + name_len + extra_len + comment_len;
  }
  return entries;
}

std::string memberBytes(std::string_view b, const ZipEntry& e, const std::string& where) {
  if (e.local_offset + 30 > b.size() || le32(b, e.local_offset) != 0x04034b50)
    throw LogError(where, 0, "the member's local header is missing (truncated archive?)");
  const std::uint64_t data = e.local_offset + 30 + le16(b, e.local_offset + 26) + le16(b, e.local_offset + 28);
  if (data + e.compressed > b.size())
    throw LogError(where, 0, "truncated: the member needs " + std::to_string(e.compressed) + " bytes, the archive holds " +
                                 std::to_string(b.size() > data ? b.size() - data : 0));
  std::string out;
  if (e.method == 0) {
    out.assign(b.substr(data, e.compressed));
  } else if (e.method == 8) {
    // The header's size is the file's word: deflate gives at most 1032 bytes
    // per byte it holds (zlib's technical details), so a larger claim is
    // refused before anything is allocated for it.
    if (e.size > e.compressed * 1032 + 1024)
      throw LogError(where, 0, "the member claims " + std::to_string(e.size) + " bytes from " +
                                   std::to_string(e.compressed) + " deflated: more than deflate can give (damaged)");
    out.resize(e.size);
    z_stream z{};
    if (inflateInit2(&z, -MAX_WBITS) != Z_OK) throw LogError(where, 0, "zlib could not start inflating");
    z.next_in = reinterpret_cast<Bytef*>(const_cast<char*>(b.data() + data));
    z.avail_in = static_cast<uInt>(e.compressed);
    z.next_out = reinterpret_cast<Bytef*>(out.data());
    z.avail_out = static_cast<uInt>(out.size());
    const int rc = inflate(&z, Z_FINISH);
    const std::size_t produced = z.total_out;
    inflateEnd(&z);
    if (rc != Z_STREAM_END || produced != e.size)
      throw LogError(where, 0, "the deflated member does not inflate to its " + std::to_string(e.size) +
                                   " bytes (damaged or truncated)");
  } else {
    throw LogError(where, 0, "compression method " + std::to_string(e.method) +
                                 " is not supported: expected stored (0) or deflate (8), as numpy.savez and "
                                 "numpy.savez_compressed write");
  }
  const auto crc = static_cast<std::uint32_t>(
      crc32(0L, reinterpret_cast<const Bytef*>(out.data()), static_cast<uInt>(out.size())));
  if (crc != e.crc) throw LogError(where, 0, "CRC mismatch: the member is damaged");
  return out;
}

}  // namespace

NpyArray parseNpy(std::string_view b, const std::string& name) {
  static constexpr std::string_view kMagic("\x93NUMPY", 6);
  if (b.size() < 10 || b.substr(0, 6) != kMagic)
    throw LogError(name, 0, b.empty() ? "the file is empty: expected a NumPy .npy file"
                                      : "not a NumPy .npy file: it does not start with \\x93NUMPY");
  const int major = static_cast<std::uint8_t>(b[6]);
  std::size_t header_len = 0, header_at = 0;
  if (major == 1) {
    header_len = le16(b, 8), header_at = 10;
  } else if (major == 2 || major == 3) {
    if (b.size() < 12) throw LogError(name, 0, "truncated: the .npy header length is cut off");
    header_len = le32(b, 8), header_at = 12;
  } else {
    throw LogError(name, 0, "NumPy format version " + std::to_string(major) + "." +
                                std::to_string(static_cast<std::uint8_t>(b[7])) + " is not known: expected 1.0, 2.0 or 3.0");
  }
  if (header_at + header_len > b.size())
    throw LogError(name, 0, "truncated: the .npy header needs " + std::to_string(header_len) + " bytes, the file has " +
                                std::to_string(b.size() - header_at));
  auto dict = HeaderParser(b.substr(header_at, header_len), name).dict();
  for (const char* key : {"descr", "fortran_order", "shape"})
    if (!dict.count(key)) throw LogError(name, 0, std::string("the .npy header has no '") + key + "'");

  NpyArray a;
  const std::string& descr = dict["descr"];
  a.descr = descr.size() >= 2 ? descr.substr(1, descr.size() - 2) : descr;
  a.shape = parseShape(dict["shape"], name);
  if (dict["fortran_order"] != "False")
    throw LogError(name, 0, "fortran_order is " + dict["fortran_order"] +
                                ": expected C order (numpy.ascontiguousarray before saving)");
  std::size_t item = 0;
  if (a.descr == "<f4" || a.descr == "<f8") {
    item = a.descr == "<f4" ? 4 : 8;
  } else if (a.descr == ">f4" || a.descr == ">f8") {
    throw LogError(name, 0, "dtype '" + a.descr + "' is big endian: expected little-endian float32 or float64 "
                                "('<f4' or '<f8'; numpy's .astype('<f4') before saving)");
  } else {
    throw LogError(name, 0, "dtype '" + a.descr + "' is not float32 or float64: expected '<f4' or '<f8'");
  }
  std::size_t count = 1;
  for (std::size_t d : a.shape) {
    if (d != 0 && count > std::numeric_limits<std::size_t>::max() / 8 / d)
      throw LogError(name, 0, "shape " + shapeText(a.shape) + " is too large");
    count *= d;
  }
  const std::size_t data_at = header_at + header_len;
  const std::size_t need = count * item, have = b.size() - data_at;
  if (have < need)
    throw LogError(name, 0, "truncated: shape " + shapeText(a.shape) + " of " + a.descr + " needs " +
                                std::to_string(need) + " data bytes, the file holds " + std::to_string(have));
  if (have > need)
    throw LogError(name, 0, std::to_string(have - need) + " bytes after the data that shape " + shapeText(a.shape) +
                                " of " + a.descr + " needs: not a single NumPy array");
  a.values.resize(count);
  for (std::size_t i = 0; i < count; ++i) {
    // Bytes in little-endian order, assembled so the host's order does not matter.
    if (item == 4) {
      const std::uint32_t u = le32(b, data_at + 4 * i);
      float f;
      std::memcpy(&f, &u, 4);
      a.values[i] = f;
    } else {
      const std::uint64_t u = le64(b, data_at + 8 * i);
      double d;
      std::memcpy(&d, &u, 8);
      a.values[i] = d;
    }
  }
  return a;
}

NpyArray readNpy(const std::string& path) { return parseNpy(readAll(path), path); }

std::vector<std::string> npzMembers(const std::string& path) {
  const std::string bytes = readAll(path);
  std::vector<std::string> names;
  for (const ZipEntry& e : centralDirectory(bytes, path))
    names.push_back(e.name.size() > 4 && e.name.compare(e.name.size() - 4, 4, ".npy") == 0
                        ? e.name.substr(0, e.name.size() - 4)
                        : e.name);
  return names;
}

NpyArray readNpz(const std::string& path, const std::string& array) {
  const std::string bytes = readAll(path);
  const auto entries = centralDirectory(bytes, path);
  std::string names;
  for (const ZipEntry& e : entries) {
    if (e.name == array + ".npy" || e.name == array) {
      const std::string where = path + " (array '" + array + "')";
      return parseNpy(memberBytes(bytes, e, where), where);
    }
    names += (names.empty() ? "" : ", ") + e.name.substr(0, e.name.rfind(".npy"));
  }
  throw LogError(path, 0, "the archive has no array '" + array + "' (it has: " + (names.empty() ? "none" : names) + ")");
}

}  // namespace egotwin::replay::npy
