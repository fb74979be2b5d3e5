// ROS 2 bag files (replay/log/rosbag.h): MCAP records and chunks (zstd,
// lz4), SQLite .db3 through libsqlite3, the message definitions they embed
// and every message's CDR bytes, decoded by replay/log/ros_message.h; then
// the import with the default topic map.
#include <exception>

#include "replay/log/importers.h"
#include "replay/log/ros_message.h"
#include "replay/log/rosbag.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = egotwin::fuzz::writeInput("bag", data, size);
  try {
    const egotwin::replay::RosBag bag(path);
    egotwin::replay::ros::RosTypeRegistry types;
    for (const auto& t : bag.topics())
      try {
        if (t.definition_encoding == "ros2msg") types.addDefinition(t.type, t.definition);
      } catch (const std::exception&) {
      }
    bag.messages({}, [&](const egotwin::replay::BagTopic& t, std::int64_t, std::string_view bytes) {
      try {
        (void)types.decode(t.type, bytes);
      } catch (const std::exception&) {
      }
    });
  } catch (const std::exception&) {
  }
  try {
    (void)egotwin::replay::importLog(path, egotwin::replay::ImportFormat::kRosbag2);
  } catch (const std::exception&) {
  }
  return 0;
}
