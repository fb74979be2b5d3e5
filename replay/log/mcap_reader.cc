#include "replay/log/mcap_reader.h"

#include <lz4frame.h>
#include <zstd.h>

#include <cstdio>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <vector>

#include "replay/log/mcap_format.h"

namespace egotwin::replay {

namespace {

using namespace mcap;  // the magic and the opcodes

// Little-endian fields of one record's body.
class Fields {
 public:
  Fields(std::string_view body, const std::string& file, std::uint64_t offset)
      : body_(body), file_(file), offset_(offset) {}

  template <typename T>
  T integer() {
    need(sizeof(T));
    T v = 0;
    for (std::size_t i = 0; i < sizeof(T); ++i)
      v |= static_cast<T>(static_cast<T>(static_cast<unsigned char>(body_[at_ + i])) << (8 * i));
    at_ += sizeof(T);
    return v;
  }
  std::string_view bytes(std::uint64_t n) {
    need(n);
    const std::string_view s = body_.substr(at_, n);
    at_ += n;
    return s;
  }
  std::string text() { return std::string(bytes(integer<std::uint32_t>())); }
  std::string_view rest() { return bytes(body_.size() - at_); }

 private:
  void need(std::uint64_t n) const {
    if (n > body_.size() - at_)
      throw std::runtime_error(file_ + ": MCAP record at byte " + std::to_string(offset_) +
                               " ends inside a field (" + std::to_string(n) + " bytes needed, " +
                               std::to_string(body_.size() - at_) + " left)");
  }
  std::string_view body_;
  const std::string& file_;
  std::uint64_t offset_;
  std::size_t at_ = 0;
};

struct FileCloser {
  void operator()(std::FILE* f) const { std::fclose(f); }
};

// The schema, channel and message records of a run of records (the data
// section's or a chunk's); others are skipped.
void visitRecord(std::uint8_t op, std::string_view body, const McapVisitor& visit, const std::string& file,
                 std::uint64_t offset) {
  Fields f(body, file, offset);
  if (op == kSchema && visit.schema) {
    McapSchema s;
    s.id = f.integer<std::uint16_t>();
    s.name = f.text();
    s.encoding = f.text();
    s.data = f.text();
    visit.schema(s);
  } else if (op == kChannel && visit.channel) {
    McapChannel c;
    c.id = f.integer<std::uint16_t>();
    c.schema = f.integer<std::uint16_t>();
    c.topic = f.text();
    c.message_encoding = f.text();
    visit.channel(c);
  } else if (op == kMessage && visit.message) {
    const auto channel = f.integer<std::uint16_t>();
    f.integer<std::uint32_t>();  // sequence
    const auto log_time = f.integer<std::uint64_t>();
    f.integer<std::uint64_t>();  // publish time
    visit.message(channel, log_time, f.rest());
  }
}

void visitChunk(std::string_view body, const McapVisitor& visit, const std::string& file, std::uint64_t offset) {
  Fields f(body, file, offset);
  f.integer<std::uint64_t>();  // message start time
  f.integer<std::uint64_t>();  // message end time
  const auto size = f.integer<std::uint64_t>();
  f.integer<std::uint32_t>();  // crc
  const std::string compression = f.text();
  const std::string_view stored = f.bytes(f.integer<std::uint64_t>());
  std::string inflated;
  std::string_view records = stored;
  if (!compression.empty()) {
    try {
      inflated = inflate(compression, stored, size);
    } catch (const std::exception& e) {
      throw std::runtime_error(file + ": MCAP chunk at byte " + std::to_string(offset) + ": " + e.what());
    }
    records = inflated;
  }
  std::size_t at = 0;
  while (at < records.size()) {
    if (records.size() - at < 9)
      throw std::runtime_error(file + ": MCAP chunk at byte " + std::to_string(offset) +
                               " ends inside a record's opcode and length");
    Fields head(records.substr(at, 9), file, offset);
    const auto op = head.integer<std::uint8_t>();
    const auto len = head.integer<std::uint64_t>();
    if (len > records.size() - at - 9)
      throw std::runtime_error(file + ": MCAP chunk at byte " + std::to_string(offset) + ": a record of " +
                               std::to_string(len) + " bytes runs past the chunk");
    visitRecord(op, records.substr(at + 9, len), visit, file, offset);
    at += 9 + len;
  }
}

}  // namespace

std::string inflate(const std::string& compression, std::string_view data, std::uint64_t size) {
  if (compression.empty()) return std::string(data);
  // The stated size is only believed as far as the codecs' ratio allows
  // (zstd at most ~32,000:1 on a stored block run; lz4 255:1), so a crafted
  // length cannot allocate far beyond the file.
  if (compression == "zstd") {
    if (size == 0) {
      const unsigned long long framed = ZSTD_getFrameContentSize(data.data(), data.size());
      if (framed == ZSTD_CONTENTSIZE_ERROR || framed == ZSTD_CONTENTSIZE_UNKNOWN)
        throw std::runtime_error("zstd data states no size");
      size = framed;
    }
    if (size / 32768 > data.size() + 1) throw std::runtime_error("zstd data claims " + std::to_string(size) +
                                                                  " bytes from " + std::to_string(data.size()));
    std::string out(size, '\0');
    const std::size_t got = ZSTD_decompress(out.data(), out.size(), data.data(), data.size());
    if (ZSTD_isError(got)) throw std::runtime_error(std::string("zstd: ") + ZSTD_getErrorName(got));
    if (got != size)
      throw std::runtime_error("zstd inflated " + std::to_string(got) + " bytes, " + std::to_string(size) +
                               " stated");
    return out;
  }
  if (compression == "lz4") {
    if (size / 256 > data.size() + 1)
      throw std::runtime_error("lz4 data claims " + std::to_string(size) + " bytes from " +
                               std::to_string(data.size()));
    LZ4F_dctx* raw = nullptr;
    if (LZ4F_isError(LZ4F_createDecompressionContext(&raw, LZ4F_VERSION)))
      throw std::runtime_error("lz4: no decompression context");
    std::unique_ptr<LZ4F_dctx, decltype(&LZ4F_freeDecompressionContext)> ctx(raw, &LZ4F_freeDecompressionContext);
    std::string out(size, '\0');
    std::size_t in_at = 0, out_at = 0;
    while (in_at < data.size()) {
      std::size_t in_n = data.size() - in_at, out_n = out.size() - out_at;
      const std::size_t hint = LZ4F_decompress(ctx.get(), out.data() + out_at, &out_n, data.data() + in_at, &in_n,
                                               nullptr);
      if (LZ4F_isError(hint)) throw std::runtime_error(std::string("lz4: ") + LZ4F_getErrorName(hint));
      in_at += in_n;
      out_at += out_n;
      if (hint == 0) break;  // the frame is whole
      if (in_n == 0 && out_n == 0) throw std::runtime_error("lz4: the frame inflates past its stated size");
    }
    if (out_at != size)
      throw std::runtime_error("lz4 inflated " + std::to_string(out_at) + " bytes, " + std::to_string(size) +
                               " stated");
    return out;
  }
  throw std::runtime_error("unknown compression '" + compression + "' (zstd, lz4 or none)");
}

void readMcap(const std::string& path, const McapVisitor& visit, bool* truncated) {
  std::unique_ptr<std::FILE, FileCloser> file(std::fopen(path.c_str(), "rb"));
  if (!file) throw std::runtime_error(path + ": cannot open: " + std::strerror(errno));
  std::fseek(file.get(), 0, SEEK_END);
  const auto file_size = static_cast<std::uint64_t>(std::ftell(file.get()));
  std::fseek(file.get(), 0, SEEK_SET);
  char magic[kMagicBytes];
  if (std::fread(magic, 1, kMagicBytes, file.get()) != kMagicBytes || std::memcmp(magic, kMagic, kMagicBytes) != 0)
    throw std::runtime_error(path + ": not an MCAP file (no \\x89MCAP0\\r\\n magic at its start)");
  if (truncated) *truncated = false;
  std::uint64_t at = 8;
  std::string body;
  while (true) {
    unsigned char head[9];
    if (std::fread(head, 1, 9, file.get()) != 9) {
      if (truncated) *truncated = true;
      return;
    }
    std::uint64_t len = 0;
    for (int i = 0; i < 8; ++i) len |= static_cast<std::uint64_t>(head[1 + i]) << (8 * i);
    const std::uint8_t op = head[0];
    if (op == kDataEnd || op == kFooter) return;
    if (len > file_size - at - 9) {
      if (truncated) *truncated = true;
      return;
    }
    const bool wanted = op == kSchema || op == kChannel || op == kMessage || op == kChunk;
    if (!wanted) {
      std::fseek(file.get(), static_cast<long>(len), SEEK_CUR);
    } else {
      body.resize(len);
      if (std::fread(body.data(), 1, len, file.get()) != len) {
        if (truncated) *truncated = true;
        return;
      }
      if (op == kChunk) visitChunk(body, visit, path, at);
      else visitRecord(op, body, visit, path, at);
    }
    at += 9 + len;
  }
}

}  // namespace egotwin::replay
