// ROS 2 messages as bags store them: the message definitions (.msg text, as
// rosbag2 and MCAP's `ros2msg` schema encoding embed them) and the CDR bytes
// of each message, decoded into a small tree that the bag importer reads
// fields from by name.
//
// Ports: in  definition text (a type's fields, then `MSG: pkg/Type` sections
//            for the types it uses, separated by lines of '='), or the
//            built-in definitions of the common types; CDR bytes;
//        out RosValue (numbers, strings, arrays, structs).
// Called by the rosbag2 importer (rosbag_importer.cc) and the tests.
//
// CDR: the 4-byte encapsulation header (0x00 0x01: little-endian, 0x00 0x00:
// big-endian), then the fields in order, each primitive aligned to its size
// (8 for 64-bit values) from the end of the header; strings are a uint32
// length counting the trailing NUL, then the bytes; sequences a uint32 count,
// then the elements; fixed arrays the elements alone (OMG DDS-XTypes 1.3,
// 7.4.1 "XCDR version 1"; the ROS 2 type system in REP 2011 / ros2 design
// "Interface definition").
#pragma once

#include <cstdint>
#include <map>
#include <memory>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

namespace egotwin::replay::ros {

// One field of a message type.
struct RosField {
  std::string name;
  std::string type;          // a primitive ("float64", "string", ...) or "pkg/Type"
  bool array = false;        // T[N], T[] or T[<=N]
  std::size_t length = 0;    // N of a fixed array T[N]; 0 for a sequence
  bool fixed = false;        // T[N]
};

struct RosType {
  std::string name;  // "pkg/Type"
  std::vector<RosField> fields;
};

// "pkg/msg/Type" and "pkg/Type" both name "pkg/Type".
std::string canonicalTypeName(std::string_view name);

// A decoded value: a number (every integer, float and bool is a double;
// 64-bit integers beyond 2^53 lose their last bits), a string, an array, or
// a struct of named fields in definition order.
struct RosValue {
  enum class Kind { kNumber, kString, kArray, kStruct };
  Kind kind = Kind::kNumber;
  double number = 0;
  std::string text;
  std::vector<RosValue> items;                         // kArray
  std::vector<std::pair<std::string, RosValue>> fields;  // kStruct

  // The field `name` of a struct; throws RosError naming it and the fields
  // there are.
  const RosValue& operator[](std::string_view name) const;
  const RosValue* find(std::string_view name) const;
  // The number / text / items; throws RosError for another kind.
  double asNumber() const;
  const std::string& asText() const;
  const std::vector<RosValue>& asArray() const;
};

class RosError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

// The types a bag's messages are decoded with: built-in definitions of the
// common types (std_msgs Header, builtin_interfaces Time, geometry_msgs
// Pose/PoseStamped/Transform/TransformStamped/..., tf2_msgs TFMessage,
// sensor_msgs JointState, std_msgs Float64MultiArray / Float32MultiArray,
// and MANUS' manus_ros2_msgs ManusGlove), then whatever definitions a bag
// embeds, which win over the built-in ones.
class RosTypeRegistry {
 public:
  RosTypeRegistry();  // the built-in types

  // Adds `type` (and every `MSG:` section of `text`) from definition text.
  // Throws RosError naming the type and the line for text it cannot read.
  void addDefinition(const std::string& type, const std::string& text);
  bool has(std::string_view type) const;
  const RosType& type(std::string_view name) const;  // RosError when unknown

  // Decodes one message's CDR bytes as `type`. Throws RosError (the type,
  // the field path, the byte offset) for bytes that end early, an unknown
  // encapsulation, or a type that uses a type never defined.
  RosValue decode(std::string_view type, std::string_view cdr) const;

 private:
  std::map<std::string, RosType, std::less<>> types_;
};

}  // namespace egotwin::replay::ros
