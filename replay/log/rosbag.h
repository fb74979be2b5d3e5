// ROS 2 bags (rosbag2) as its storage plugins write them: a bag folder with
// `metadata.yaml` and its `.mcap` or `.db3` files, or one such file alone.
//
//   .mcap  the mcap storage plugin (the default since Iron): MCAP with the
//          `ros2` profile, CDR messages, each topic's schema the type's
//          definition (`ros2msg`).
//   .db3   the sqlite3 plugin (Humble's default): tables `topics` (id, name,
//          type, serialization_format, ...) and `messages` (topic_id,
//          timestamp in ns, data), and from Iron on `message_definitions`
//          (topic_type, encoding, encoded_message_definition).
//
// metadata.yaml's `compression_format: zstd` with `compression_mode:
// message` (each message's bytes compressed) or `file` (each file, named
// `<file>.zstd`) is inflated here.
//
// Ports: in  a bag folder or file;
//        out its topics (name, type, counts, the definition it embeds) and
//            its messages in time order, to a callback.
// Called by the rosbag2 importer (rosbag_importer.cc) and `inspect-log`.
#pragma once

#include <cstdint>
#include <functional>
#include <string>
#include <string_view>
#include <vector>

namespace egotwin::replay {

struct BagTopic {
  std::string name;                 // "/joint_states"
  std::string type;                 // "sensor_msgs/msg/JointState"
  std::string serialization = "cdr";
  std::string definition;           // the embedded .msg text, "" when none
  std::string definition_encoding;  // "ros2msg", "ros2idl" or ""
  std::uint64_t messages = 0;
  std::int64_t first_ns = 0, last_ns = 0;  // receive times
};

class RosBag {
 public:
  // Opens `path` and lists its topics (a pass over its messages for their
  // counts). Throws std::runtime_error naming the file for a folder without
  // metadata.yaml or a bag file, a file of neither kind, or one that cannot
  // be read.
  explicit RosBag(const std::string& path);
  ~RosBag();  // removes what it inflated
  RosBag(const RosBag&) = delete;
  RosBag& operator=(const RosBag&) = delete;

  const std::string& path() const { return path_; }
  const std::string& storage() const { return storage_; }  // "mcap" or "sqlite3"
  const std::vector<BagTopic>& topics() const { return topics_; }
  const std::vector<std::string>& files() const { return files_; }
  const BagTopic* topic(std::string_view name) const;

  // Each message of the topics `wanted` names (indexes into topics();
  // empty: all), in receive-time order across files (stable for equal
  // times), with its bytes as stored (inflated when the bag compresses
  // messages).
  using Visit = std::function<void(const BagTopic&, std::int64_t time_ns, std::string_view data)>;
  void messages(const std::vector<int>& wanted, const Visit& visit) const;

 private:

  std::string path_;
  std::string storage_;
  std::string message_compression_;  // "zstd" when each message is compressed
  bool file_compression_ = false;
  std::vector<std::string> files_;
  std::vector<BagTopic> topics_;
  std::string inflated_dir_;  // where `file` compression was inflated to
};

}  // namespace egotwin::replay
