#include "replay/log/ros_message.h"

#include <algorithm>
#include <cstring>
#include <sstream>

namespace egotwin::replay::ros {

namespace {

// The common types' fields, from ROS 2's common_interfaces (std_msgs,
// geometry_msgs, sensor_msgs), geometry2 (tf2_msgs), rcl_interfaces
// (builtin_interfaces), and the MANUS ROS 2 package's glove message
// (manus_ros2_msgs; its ergonomics values are degrees, named as the SDK's
// ErgonomicsDataType without the hand prefix).
constexpr const char* kBuiltIn[][2] = {
    {"builtin_interfaces/Time", "int32 sec\nuint32 nanosec\n"},
    {"builtin_interfaces/Duration", "int32 sec\nuint32 nanosec\n"},
    {"std_msgs/Header", "builtin_interfaces/Time stamp\nstring frame_id\n"},
    {"geometry_msgs/Point", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/Vector3", "float64 x\nfloat64 y\nfloat64 z\n"},
    {"geometry_msgs/Quaternion", "float64 x 0\nfloat64 y 0\nfloat64 z 0\nfloat64 w 1\n"},
    {"geometry_msgs/Pose", "Point position\nQuaternion orientation\n"},
    {"geometry_msgs/PoseStamped", "std_msgs/Header header\nPose pose\n"},
    {"geometry_msgs/Transform", "Vector3 translation\nQuaternion rotation\n"},
    {"geometry_msgs/TransformStamped", "std_msgs/Header header\nstring child_frame_id\nTransform transform\n"},
    {"tf2_msgs/TFMessage", "geometry_msgs/TransformStamped[] transforms\n"},
    {"sensor_msgs/JointState",
     "std_msgs/Header header\nstring[] name\nfloat64[] position\nfloat64[] velocity\nfloat64[] effort\n"},
    {"std_msgs/MultiArrayDimension", "string label\nuint32 size\nuint32 stride\n"},
    {"std_msgs/MultiArrayLayout", "MultiArrayDimension[] dim\nuint32 data_offset\n"},
    {"std_msgs/Float64MultiArray", "MultiArrayLayout layout\nfloat64[] data\n"},
    {"std_msgs/Float32MultiArray", "MultiArrayLayout layout\nfloat32[] data\n"},
    {"manus_ros2_msgs/ManusRawNode",
     "int32 node_id\nint32 parent_node_id\nstring joint_type\nstring chain_type\ngeometry_msgs/Pose pose\n"},
    {"manus_ros2_msgs/ManusErgonomics", "string type\nfloat32 value\n"},
    {"manus_ros2_msgs/ManusGlove",
     "int32 glove_id\nstring side\nint32 raw_node_count\nManusRawNode[] raw_nodes\nint32 ergonomics_count\n"
     "ManusErgonomics[] ergonomics\ngeometry_msgs/Quaternion raw_sensor_orientation\nint32 raw_sensor_count\n"
     "geometry_msgs/Pose[] raw_sensor\n"},
};

// Bytes of a primitive on the wire (0: not a primitive; strings are their own case).
std::size_t primitiveSize(std::string_view t) {
  if (t == "bool" || t == "byte" || t == "char" || t == "int8" || t == "uint8") return 1;
  if (t == "int16" || t == "uint16") return 2;
  if (t == "int32" || t == "uint32" || t == "float32") return 4;
  if (t == "int64" || t == "uint64" || t == "float64") return 8;
  return 0;
}
bool isString(std::string_view t) { return t == "string" || t == "wstring"; }
bool isPrimitive(std::string_view t) { return primitiveSize(t) > 0 || isString(t); }

std::string trimmed(std::string_view s) {
  std::size_t a = 0, b = s.size();
  while (a < b && (s[a] == ' ' || s[a] == '\t' || s[a] == '\r')) ++a;
  while (b > a && (s[b - 1] == ' ' || s[b - 1] == '\t' || s[b - 1] == '\r')) --b;
  return std::string(s.substr(a, b - a));
}

std::string packageOf(const std::string& type) {
  const auto slash = type.find('/');
  return slash == std::string::npos ? std::string() : type.substr(0, slash);
}

// One field line ("float64[3] x 0", "string<=8 name", "Header header") of
// `owner`; false for a constant ("int32 FOO=1") or a blank line.
bool parseField(const std::string& owner, std::string line, RosField& field, long line_no) {
  const auto hash = line.find('#');
  if (hash != std::string::npos) line.resize(hash);
  std::istringstream words(line);
  std::string type, name;
  if (!(words >> type)) return false;
  if (!(words >> name))
    throw RosError(owner + ": definition line " + std::to_string(line_no) + ": '" + trimmed(line) +
                   "' has a type and no field name");
  if (name.find('=') != std::string::npos) return false;  // a constant
  std::string rest;
  if (words >> rest && rest.front() == '=') return false;  // "int32 FOO = 1"
  field = RosField{};
  field.name = name;
  const auto bracket = type.find('[');
  if (bracket != std::string::npos) {
    const auto close = type.find(']', bracket);
    if (close == std::string::npos)
      throw RosError(owner + ": definition line " + std::to_string(line_no) + ": unclosed '[' in '" + type + "'");
    const std::string bound = type.substr(bracket + 1, close - bracket - 1);
    field.array = true;
    if (!bound.empty() && bound.rfind("<=", 0) != 0) {
      field.fixed = true;
      try {
        field.length = std::stoul(bound);
      } catch (const std::exception&) {
        throw RosError(owner + ": definition line " + std::to_string(line_no) + ": array length '" + bound +
                       "' is not a number");
      }
    }
    type.resize(bracket);
  }
  const auto bounded = type.find("<=");
  if (bounded != std::string::npos) type.resize(bounded);  // string<=N
  if (!isPrimitive(type)) {
    if (type == "Header") type = "std_msgs/Header";
    else if (type.find('/') == std::string::npos) type = packageOf(owner) + "/" + type;
    type = canonicalTypeName(type);
  }
  field.type = type;
  return true;
}

class CdrReader {
 public:
  CdrReader(std::string_view bytes, std::string_view type) : type_(type) {
    if (bytes.size() < 4) fail("fewer than 4 bytes, no CDR encapsulation header", "");
    const auto kind = static_cast<unsigned char>(bytes[1]);
    if (bytes[0] != 0 || kind > 1)
      fail("encapsulation " + std::to_string(static_cast<unsigned char>(bytes[0])) + "." + std::to_string(kind) +
               " is not plain CDR (0.0 big-endian, 0.1 little-endian)",
           "");
    big_endian_ = kind == 0;
    data_ = bytes.substr(4);
  }

  std::size_t remaining() const { return data_.size() - at_; }

  double primitive(std::string_view t, std::size_t size, const std::string& path) {
    align(size, path);
    need(size, path);
    unsigned char b[8];
    std::memcpy(b, data_.data() + at_, size);
    at_ += size;
    if (big_endian_) std::reverse(b, b + size);
    auto as = [&b](auto v) {
      std::memcpy(&v, b, sizeof v);
      return static_cast<double>(v);
    };
    if (t == "float64") return as(double{});
    if (t == "float32") return as(float{});
    if (t == "int8") return as(std::int8_t{});
    if (t == "int16") return as(std::int16_t{});
    if (t == "uint16") return as(std::uint16_t{});
    if (t == "int32") return as(std::int32_t{});
    if (t == "uint32") return as(std::uint32_t{});
    if (t == "int64") return as(std::int64_t{});
    if (t == "uint64") return as(std::uint64_t{});
    return as(std::uint8_t{});  // bool, byte, char, uint8
  }

  std::uint32_t count(const std::string& path) {
    return static_cast<std::uint32_t>(primitive("uint32", 4, path));
  }

  std::string text(std::string_view t, const std::string& path) {
    const std::uint32_t n = count(path);
    if (t == "wstring") {  // uint32 code units of 4 bytes (no terminator); kept as their low bytes
      if (n > remaining() / 4) need(std::size_t{n} * 4, path);
      std::string s;
      for (std::uint32_t i = 0; i < n; ++i) s += static_cast<char>(primitive("uint32", 4, path));
      return s;
    }
    need(n, path);
    std::string s(data_.substr(at_, n));
    at_ += n;
    if (!s.empty() && s.back() == '\0') s.pop_back();
    return s;
  }

  [[noreturn]] void fail(const std::string& what, const std::string& path) const {
    throw RosError(std::string(type_) + (path.empty() ? "" : " field " + path) + " at byte " +
                   std::to_string(at_ + 4) + ": " + what);
  }

  void need(std::size_t n, const std::string& path) const {
    if (n > remaining())
      fail("the message ends early (" + std::to_string(n) + " bytes needed, " + std::to_string(remaining()) +
               " left)",
           path);
  }

 private:
  void align(std::size_t n, const std::string& path) {
    const std::size_t to = (at_ + n - 1) / n * n;
    if (to > data_.size()) need(to - at_, path);
    at_ = to;
  }

  std::string_view type_;
  std::string_view data_;
  std::size_t at_ = 0;
  bool big_endian_ = false;
};

}  // namespace

std::string canonicalTypeName(std::string_view name) {
  std::string s(name);
  const auto msg = s.find("/msg/");
  if (msg != std::string::npos) s.erase(msg, 4);
  return s;
}

const RosValue* RosValue::find(std::string_view name) const {
  for (const auto& [n, v] : fields)
    if (n == name) return &v;
  return nullptr;
}

const RosValue& RosValue::operator[](std::string_view name) const {
  if (const RosValue* v = find(name)) return *v;
  std::string names;
  for (const auto& f : fields) names += (names.empty() ? "" : ", ") + f.first;
  throw RosError("no field '" + std::string(name) + "' (fields: " + (names.empty() ? "none" : names) + ")");
}

double RosValue::asNumber() const {
  if (kind != Kind::kNumber) throw RosError("a number was expected");
  return number;
}
const std::string& RosValue::asText() const {
  if (kind != Kind::kString) throw RosError("a string was expected");
  return text;
}
const std::vector<RosValue>& RosValue::asArray() const {
  if (kind != Kind::kArray) throw RosError("an array was expected");
  return items;
}

RosTypeRegistry::RosTypeRegistry() {
  for (const auto& [name, text] : kBuiltIn) addDefinition(name, text);
}

void RosTypeRegistry::addDefinition(const std::string& type, const std::string& text) {
  std::string current = canonicalTypeName(type);
  RosType building{current, {}};
  std::istringstream lines(text);
  std::string line;
  long line_no = 0;
  auto store = [this](RosType& t) {
    if (!t.name.empty()) types_[t.name] = std::move(t);
  };
  while (std::getline(lines, line)) {
    ++line_no;
    const std::string t = trimmed(line);
    if (t.size() >= 3 && t.find_first_not_of('=') == std::string::npos) continue;  // section separator
    if (t.rfind("MSG:", 0) == 0) {
      store(building);
      building = RosType{canonicalTypeName(trimmed(t.substr(4))), {}};
      if (building.name.find('/') == std::string::npos)
        throw RosError(type + ": definition line " + std::to_string(line_no) + ": '" + t +
                       "' names no package");
      continue;
    }
    RosField field;
    if (parseField(building.name, t, field, line_no)) building.fields.push_back(std::move(field));
  }
  store(building);
}

bool RosTypeRegistry::has(std::string_view type) const { return types_.count(canonicalTypeName(type)) > 0; }

const RosType& RosTypeRegistry::type(std::string_view name) const {
  const auto it = types_.find(canonicalTypeName(name));
  if (it == types_.end()) throw RosError("message type '" + std::string(name) + "' has no definition");
  return it->second;
}

namespace {

void decodeInto(const RosTypeRegistry& registry, const RosType& type, CdrReader& in, RosValue& out,
                const std::string& path, int depth);

RosValue decodeOne(const RosTypeRegistry& registry, const std::string& t, CdrReader& in, const std::string& path,
                   int depth) {
  RosValue v;
  if (const std::size_t size = primitiveSize(t)) {
    v.number = in.primitive(t, size, path);
  } else if (isString(t)) {
    v.kind = RosValue::Kind::kString;
    v.text = in.text(t, path);
  } else {
    if (!registry.has(t)) in.fail("type '" + t + "' has no definition", path);
    decodeInto(registry, registry.type(t), in, v, path, depth + 1);
  }
  return v;
}

void decodeInto(const RosTypeRegistry& registry, const RosType& type, CdrReader& in, RosValue& out,
                const std::string& path, int depth) {
  if (depth > 64) in.fail("types nested more than 64 deep", path);
  out.kind = RosValue::Kind::kStruct;
  out.fields.reserve(type.fields.size());
  for (const RosField& f : type.fields) {
    const std::string here = path.empty() ? f.name : path + "." + f.name;
    if (!f.array) {
      out.fields.emplace_back(f.name, decodeOne(registry, f.type, in, here, depth));
      continue;
    }
    const std::size_t n = f.fixed ? f.length : in.count(here);
    // Every element takes at least a byte (a string or a sequence at least
    // its 4-byte length): a count the rest of the message cannot hold is
    // refused before anything is allocated.
    const std::size_t least = primitiveSize(f.type) ? primitiveSize(f.type) : isString(f.type) ? 4 : 1;
    if (n > in.remaining() / least) in.need(n * least, here);
    RosValue array;
    array.kind = RosValue::Kind::kArray;
    array.items.resize(n);
    if (const std::size_t size = primitiveSize(f.type)) {  // the common case, without a path per element
      for (RosValue& item : array.items) item.number = in.primitive(f.type, size, here);
      out.fields.emplace_back(f.name, std::move(array));
      continue;
    }
    array.items.clear();
    for (std::size_t i = 0; i < n; ++i)
      array.items.push_back(decodeOne(registry, f.type, in, here + "[" + std::to_string(i) + "]", depth));
    out.fields.emplace_back(f.name, std::move(array));
  }
}

}  // namespace

RosValue RosTypeRegistry::decode(std::string_view type, std::string_view cdr) const {
  const RosType& t = this->type(type);
  CdrReader in(cdr, t.name);
  RosValue out;
  decodeInto(*this, t, in, out, "", 0);
  return out;
}

}  // namespace egotwin::replay::ros
