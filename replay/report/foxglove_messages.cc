#include "replay/report/foxglove_messages.h"

#include <algorithm>
#include <charconv>
#include <cmath>

#include <Eigen/Geometry>

#include "twin/base64.h"
#include "twin/urdf_writer.h"

namespace egotwin::replay::foxglove {

namespace {

using nlohmann::json;

json number() { return {{"type", "number"}}; }
json text() { return {{"type", "string"}}; }
json object(json properties) { return {{"type", "object"}, {"properties", std::move(properties)}}; }
json arrayOf(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }
json time() { return object({{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}}); }
json vector3() { return object({{"x", number()}, {"y", number()}, {"z", number()}}); }
json quaternion() { return object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}}); }
json titled(const char* title, json schema) {
  schema["title"] = title;
  return schema;
}

// Frame and joint names are the model's (letters, digits, _ - .), escaped
// all the same.
void quoted(std::string& s, const std::string& t) { s += json(t).dump(); }
void xyz(std::string& s, const Eigen::Vector3d& p) {
  s += "{\"x\":";
  appendNumber(s, p.x());
  s += ",\"y\":";
  appendNumber(s, p.y());
  s += ",\"z\":";
  appendNumber(s, p.z());
  s += '}';
}

void transform(std::string& s, std::uint64_t ns, const std::string& parent, const std::string& child,
               const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  s += "{\"timestamp\":";
  appendStamp(s, ns);
  s += ",\"parent_frame_id\":";
  quoted(s, parent);
  s += ",\"child_frame_id\":";
  quoted(s, child);
  s += ",\"translation\":";
  xyz(s, X.translation());
  s += ",\"rotation\":{\"x\":";
  appendNumber(s, q.x());
  s += ",\"y\":";
  appendNumber(s, q.y());
  s += ",\"z\":";
  appendNumber(s, q.z());
  s += ",\"w\":";
  appendNumber(s, q.w());
  s += "}}";
}

}  // namespace

void appendNumber(std::string& s, double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  s.append(b, r.ptr);
}

void appendStamp(std::string& s, std::uint64_t ns) {
  char b[24];
  s += "{\"sec\":";
  s.append(b, std::to_chars(b, b + sizeof b, ns / 1000000000ull).ptr);
  s += ",\"nsec\":";
  s.append(b, std::to_chars(b, b + sizeof b, ns % 1000000000ull).ptr);
  s += '}';
}

json frameTransformsSchema() {
  const json one = object({{"timestamp", time()},
                           {"parent_frame_id", text()},
                           {"child_frame_id", text()},
                           {"translation", vector3()},
                           {"rotation", quaternion()}});
  return titled("foxglove.FrameTransforms", object({{"transforms", arrayOf(one)}}));
}

json jointStateSchema() {
  const json numbers = arrayOf(number());
  return titled("sensor_msgs/JointState",
                object({{"header", object({{"stamp", time()}, {"frame_id", text()}})},
                        {"name", arrayOf(text())},
                        {"position", numbers},
                        {"velocity", numbers},
                        {"effort", numbers}}));
}

json stringSchema() { return titled("std_msgs/String", object({{"data", text()}})); }

// The fields an entity of spheres uses, every primitive list present.
json sceneUpdateSchema() {
  const json color = object({{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}});
  const json sphere =
      object({{"pose", object({{"position", vector3()}, {"orientation", quaternion()}})}, {"size", vector3()}, {"color", color}});
  const json entity = object({{"timestamp", time()},
                              {"frame_id", text()},
                              {"id", text()},
                              {"lifetime", time()},
                              {"frame_locked", {{"type", "boolean"}}},
                              {"metadata", arrayOf(object({{"key", text()}, {"value", text()}}))},
                              {"arrows", arrayOf(object({}))},
                              {"cubes", arrayOf(object({}))},
                              {"spheres", arrayOf(sphere)},
                              {"cylinders", arrayOf(object({}))},
                              {"lines", arrayOf(object({}))},
                              {"triangles", arrayOf(object({}))},
                              {"texts", arrayOf(object({}))},
                              {"models", arrayOf(object({}))}});
  return titled("foxglove.SceneUpdate", object({{"deletions", arrayOf(object({}))}, {"entities", arrayOf(entity)}}));
}

json compressedImageSchema() {
  return titled("foxglove.CompressedImage",
                object({{"timestamp", time()},
                        {"frame_id", text()},
                        {"data", {{"type", "string"}, {"contentEncoding", "base64"}}},
                        {"format", text()}}));
}

std::uint64_t nanoseconds(double t) { return t > 0 ? static_cast<std::uint64_t>(std::llround(t * 1e9)) : 0; }

void appendFrameTransforms(std::string& out, const twin::RobotModel& m, const twin::KinematicsData& data,
                           std::uint64_t ns) {
  out += "{\"transforms\":[";
  transform(out, ns, "world", m.link_name[0], data.X_WL[0]);
  for (std::size_t l = 1; l < m.link_name.size(); ++l) {
    const int p = m.link_parent[l];
    out += ',';
    transform(out, ns, m.link_name[p], m.link_name[l], data.X_WL[p].inverse() * data.X_WL[l]);
  }
  out += "]}";
}

std::string jointNames(const twin::RobotModel& m) {
  std::string names = "[";
  for (int c = 0; c < m.nq; ++c) {
    if (c) names += ',';
    quoted(names, m.joint_name[m.q_joint[c]]);
  }
  return names + ']';
}

void appendJointState(std::string& out, const std::string& names, const Eigen::VectorXd& q, std::uint64_t ns) {
  out += "{\"header\":{\"stamp\":";
  appendStamp(out, ns);
  out += ",\"frame_id\":\"\"},\"name\":";
  out += names;
  out += ",\"position\":[";
  for (int c = 0; c < q.size(); ++c) {
    if (c) out += ',';
    appendNumber(out, q[c]);
  }
  out += "],\"velocity\":[],\"effort\":[]}";
}

std::size_t appendContacts(std::string& out, const std::string& frame_id,
                           const std::vector<twin::LinkPairDistance>& pairs, std::uint64_t ns) {
  std::size_t spheres = 0;
  out += "{\"deletions\":[],\"entities\":[{\"timestamp\":";
  appendStamp(out, ns);
  out += ",\"frame_id\":";
  quoted(out, frame_id);
  out += ",\"id\":\"contacts\",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":false,\"metadata\":[],"
         "\"arrows\":[],\"cubes\":[],\"spheres\":[";
  for (const twin::LinkPairDistance& d : pairs) {
    if (d.distance >= 0) continue;
    const double size = std::max(0.002, -d.distance);  // m
    if (spheres++) out += ',';
    out += "{\"pose\":{\"position\":";
    xyz(out, 0.5 * (d.p_a + d.p_b));
    out += ",\"orientation\":{\"x\":0,\"y\":0,\"z\":0,\"w\":1}},\"size\":";
    xyz(out, Eigen::Vector3d::Constant(size));
    out += ",\"color\":{\"r\":1,\"g\":0,\"b\":0,\"a\":0.8}}";
  }
  out += "],\"cylinders\":[],\"lines\":[],\"triangles\":[],\"texts\":[],\"models\":[]}]}";
  return spheres;
}

std::string compressedImage(const std::string& frame_id, const std::string& jpeg, std::uint64_t ns) {
  std::string out = "{\"timestamp\":";
  appendStamp(out, ns);
  out += ",\"frame_id\":";
  quoted(out, frame_id);
  out += ",\"format\":\"jpeg\",\"data\":\"" + twin::base64Encode(jpeg) + "\"}";
  return out;
}

std::string robotDescription(const twin::RobotModel& m) { return json({{"data", twin::writeUrdf(m)}}).dump(); }

}  // namespace egotwin::replay::foxglove
