#include "replay/report/mcap_writer.h"

#include <cerrno>
#include <cstdio>
#include <cstring>
#include <stdexcept>

#include "replay/log/mcap_format.h"

namespace egotwin::replay {

namespace {

// Little-endian fields, as every MCAP number is.
void put(std::string& s, std::uint64_t v, int bytes) {
  for (int i = 0; i < bytes; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void u8(std::string& s, std::uint8_t v) { put(s, v, 1); }
void u16(std::string& s, std::uint16_t v) { put(s, v, 2); }
void u32(std::string& s, std::uint32_t v) { put(s, v, 4); }
void u64(std::string& s, std::uint64_t v) { put(s, v, 8); }
// String and Bytes: a uint32 length, then the bytes.
void str(std::string& s, const std::string& v) {
  u32(s, static_cast<std::uint32_t>(v.size()));
  s += v;
}

using namespace mcap;  // the magic and the opcodes

}  // namespace

McapWriter::McapWriter(const std::string& path, const std::string& profile)
    : file_(std::make_unique<twin::AtomicFile>(path)) {
  out_ = std::fopen(file_->temporaryPath().c_str(), "wb");
  if (!out_) throw std::runtime_error(path + ": cannot create the MCAP file: " + std::strerror(errno));
  if (std::fwrite(kMagic, 1, kMagicBytes, out_) != kMagicBytes) throw std::runtime_error(path + ": cannot write: " + std::strerror(errno));
  offset_ = 8;
  std::string header;
  str(header, profile);
  str(header, "egotwin");
  record(kHeader, header);
}

McapWriter::~McapWriter() {
  if (out_) std::fclose(out_);
  if (!closed_) file_->discard();
}

void McapWriter::record(std::uint8_t opcode, const std::string& body) {
  std::string head;
  u8(head, opcode);
  u64(head, body.size());
  if (std::fwrite(head.data(), 1, head.size(), out_) != head.size() ||
      std::fwrite(body.data(), 1, body.size(), out_) != body.size())
    throw std::runtime_error(file_->path() + ": cannot write: " + std::strerror(errno));
  offset_ += head.size() + body.size();
}

std::string McapWriter::schemaBody(std::uint16_t id) const {
  const Schema& s = schemas_.at(id);
  std::string b;
  u16(b, id);
  str(b, s.name);
  str(b, s.encoding);
  str(b, s.data);
  return b;
}

std::string McapWriter::channelBody(std::uint16_t id) const {
  const Channel& c = channels_.at(id);
  std::string b;
  u16(b, id);
  u16(b, c.schema);
  str(b, c.topic);
  str(b, c.encoding);
  u32(b, 0);  // metadata: an empty map
  return b;
}

std::uint16_t McapWriter::addSchema(const std::string& name, const std::string& encoding, const std::string& data) {
  const auto id = static_cast<std::uint16_t>(schemas_.size() + 1);
  schemas_[id] = {name, encoding, data};
  record(kSchema, schemaBody(id));
  return id;
}

std::uint16_t McapWriter::addChannel(const std::string& topic, std::uint16_t schema, const std::string& encoding) {
  if (!schemas_.count(schema)) throw std::logic_error("MCAP: channel " + topic + " on an unknown schema");
  const auto id = static_cast<std::uint16_t>(channels_.size() + 1);
  channels_[id] = {topic, encoding, schema, 0, 0};
  record(kChannel, channelBody(id));
  return id;
}

void McapWriter::write(std::uint16_t channel, std::uint64_t log_time_ns, const std::string& data) {
  Channel& c = channels_.at(channel);
  // The record's head and the message's fields, then the data as it is (no copy).
  std::string head;
  u8(head, kMessage);
  u64(head, 2 + 4 + 8 + 8 + data.size());
  u16(head, channel);
  u32(head, c.sequence++);
  u64(head, log_time_ns);
  u64(head, log_time_ns);  // publish time: the same clock
  if (std::fwrite(head.data(), 1, head.size(), out_) != head.size() ||
      std::fwrite(data.data(), 1, data.size(), out_) != data.size())
    throw std::runtime_error(file_->path() + ": cannot write: " + std::strerror(errno));
  offset_ += head.size() + data.size();
  ++c.messages;
  if (messages_ == 0 || log_time_ns < first_ns_) first_ns_ = log_time_ns;
  if (messages_ == 0 || log_time_ns > last_ns_) last_ns_ = log_time_ns;
  ++messages_;
}

void McapWriter::close() {
  if (closed_) return;
  std::string end;
  u32(end, 0);  // data section CRC: not computed
  record(kDataEnd, end);

  // The summary: schemas, channels, statistics, each group's offset.
  const std::uint64_t summary_start = offset_;
  struct Group {
    std::uint8_t opcode;
    std::uint64_t start, length;
  };
  std::vector<Group> groups;
  std::uint64_t start = offset_;
  for (const auto& [id, s] : schemas_) record(kSchema, schemaBody(id));
  if (!schemas_.empty()) groups.push_back({kSchema, start, offset_ - start});
  start = offset_;
  for (const auto& [id, c] : channels_) record(kChannel, channelBody(id));
  if (!channels_.empty()) groups.push_back({kChannel, start, offset_ - start});
  start = offset_;
  std::string stats;
  u64(stats, messages_);
  u16(stats, static_cast<std::uint16_t>(schemas_.size()));
  u32(stats, static_cast<std::uint32_t>(channels_.size()));
  u32(stats, 0);  // attachments
  u32(stats, 0);  // metadata
  u32(stats, 0);  // chunks
  u64(stats, first_ns_);
  u64(stats, last_ns_);
  std::string counts;
  for (const auto& [id, c] : channels_) {
    u16(counts, id);
    u64(counts, c.messages);
  }
  str(stats, counts);
  record(kStatistics, stats);
  groups.push_back({kStatistics, start, offset_ - start});
  const std::uint64_t offsets_start = offset_;
  for (const Group& g : groups) {
    std::string b;
    u8(b, g.opcode);
    u64(b, g.start);
    u64(b, g.length);
    record(kSummaryOffset, b);
  }
  std::string footer;
  u64(footer, summary_start);
  u64(footer, offsets_start);
  u32(footer, 0);  // summary CRC: not computed
  record(kFooter, footer);
  if (std::fwrite(kMagic, 1, kMagicBytes, out_) != kMagicBytes || std::fclose(out_) != 0) {
    out_ = nullptr;
    throw std::runtime_error(file_->path() + ": cannot write: " + std::strerror(errno));
  }
  out_ = nullptr;
  file_->commit();
  closed_ = true;
}

}  // namespace egotwin::replay
