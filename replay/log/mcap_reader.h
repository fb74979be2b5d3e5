// MCAP files read record by record (https://mcap.dev/spec, format version
// 0): schemas, channels and messages, inside chunks or outside them, in file
// order. Chunks compressed with zstd or lz4 (LZ4's frame format) are
// inflated through Debian's libzstd and liblz4. The summary and the indexes
// are not needed to read every message, so a file whose writer died before
// its summary still reads, up to its last whole record.
//
// Ports: in  an .mcap file;
//        out callbacks per schema, channel and message, in file order.
// Called by the rosbag2 reader (rosbag.h) and the tests.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>

namespace egotwin::replay {

struct McapSchema {
  std::uint16_t id = 0;
  std::string name, encoding, data;  // ROS 2: "pkg/msg/Type", "ros2msg" or "ros2idl", the definition
};

struct McapChannel {
  std::uint16_t id = 0, schema = 0;
  std::string topic, message_encoding;  // ROS 2: "cdr"
};

struct McapVisitor {
  std::function<void(const McapSchema&)> schema;
  std::function<void(const McapChannel&)> channel;
  // Log time in ns; the bytes are valid during the call only.
  std::function<void(std::uint16_t channel, std::uint64_t log_time_ns, std::string_view data)> message;
};

// Reads `path` from its magic to its data end. Throws std::runtime_error
// naming the file and the byte offset for a file that is not MCAP, a record
// that ends past the file, a chunk that does not inflate to its stated size,
// or an unknown compression. A file cut short after its last whole record
// reads up to it; `truncated` (when given) says so.
void readMcap(const std::string& path, const McapVisitor& visit, bool* truncated = nullptr);

// Inflates `data` compressed as `compression` ("zstd", "lz4" frame, or ""
// for none) to exactly `size` bytes (0: whatever the frame says, zstd only).
// Throws std::runtime_error saying what went wrong.
std::string inflate(const std::string& compression, std::string_view data, std::uint64_t size);

}  // namespace egotwin::replay
