// MCAP files (https://mcap.dev/spec, format version 0), written as Foxglove
// and the `mcap` tools read them: the magic, a header, schemas, channels and
// messages, the data end, then a summary (the schemas and channels again
// and the statistics, with their offsets) and the footer. Unchunked and
// uncompressed: each message is written as it comes, and readers without
// chunk indexes read the data section in order. CRC fields are 0 ("not
// computed", as the spec allows).
//
// The file is written under a temporary name and renamed when closed, so a
// failed run leaves none.
//
// Ports: in  schemas (name, encoding, text), channels (topic, encoding),
//            messages (channel, nanosecond times, bytes);
//        out one .mcap file.
// Called by the replay's MCAP output (replay_mcap.h).
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "twin/atomic_file.h"

namespace egotwin::replay {

class McapWriter {
 public:
  // Throws std::runtime_error naming the file when it cannot be created.
  explicit McapWriter(const std::string& path, const std::string& profile = "");
  ~McapWriter();  // an unclosed file is discarded
  McapWriter(const McapWriter&) = delete;
  McapWriter& operator=(const McapWriter&) = delete;

  // Ids from 1.
  std::uint16_t addSchema(const std::string& name, const std::string& encoding, const std::string& data);
  std::uint16_t addChannel(const std::string& topic, std::uint16_t schema, const std::string& message_encoding);
  void write(std::uint16_t channel, std::uint64_t log_time_ns, const std::string& data);

  // Writes the summary and footer and renames the file into place.
  void close();

 private:
  struct Schema {
    std::string name, encoding, data;
  };
  struct Channel {
    std::string topic, encoding;
    std::uint16_t schema = 0;
    std::uint32_t sequence = 0;
    std::uint64_t messages = 0;
  };
  void record(std::uint8_t opcode, const std::string& body);
  std::string schemaBody(std::uint16_t id) const;
  std::string channelBody(std::uint16_t id) const;

  std::unique_ptr<twin::AtomicFile> file_;
  std::FILE* out_ = nullptr;
  std::uint64_t offset_ = 0;
  std::map<std::uint16_t, Schema> schemas_;
  std::map<std::uint16_t, Channel> channels_;
  std::uint64_t messages_ = 0, first_ns_ = 0, last_ns_ = 0;
  bool closed_ = false;
};

}  // namespace egotwin::replay
