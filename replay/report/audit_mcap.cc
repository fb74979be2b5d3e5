#include "replay/report/audit_mcap.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <charconv>
#include <cmath>

namespace egotwin::replay {

namespace {

using nlohmann::json;

json number() { return {{"type", "number"}}; }
json object(json properties) { return {{"type", "object"}, {"properties", std::move(properties)}}; }
json arrayOf(json items) { return {{"type", "array"}, {"items", std::move(items)}}; }

// foxglove.SceneUpdate as its JSON schema gives it
// (https://docs.foxglove.dev/docs/visualization/message-schemas/scene-update):
// the fields an entity of spheres uses, every primitive list present.
json sceneUpdateSchema() {
  const json time = object({{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}});
  const json vector3 = object({{"x", number()}, {"y", number()}, {"z", number()}});
  const json quaternion = object({{"x", number()}, {"y", number()}, {"z", number()}, {"w", number()}});
  const json color = object({{"r", number()}, {"g", number()}, {"b", number()}, {"a", number()}});
  const json sphere = object(
      {{"pose", object({{"position", vector3}, {"orientation", quaternion}})}, {"size", vector3}, {"color", color}});
  const json entity = object({{"timestamp", time},
                              {"frame_id", {{"type", "string"}}},
                              {"id", {{"type", "string"}}},
                              {"lifetime", time},
                              {"frame_locked", {{"type", "boolean"}}},
                              {"metadata", arrayOf(object({{"key", {{"type", "string"}}}, {"value", {{"type", "string"}}}}))},
                              {"arrows", arrayOf(object({}))},
                              {"cubes", arrayOf(object({}))},
                              {"spheres", arrayOf(sphere)},
                              {"cylinders", arrayOf(object({}))},
                              {"lines", arrayOf(object({}))},
                              {"triangles", arrayOf(object({}))},
                              {"texts", arrayOf(object({}))},
                              {"models", arrayOf(object({}))}});
  json schema = object({{"deletions", arrayOf(object({}))}, {"entities", arrayOf(entity)}});
  schema["title"] = "foxglove.SceneUpdate";
  return schema;
}

json figuresSchema() {
  json schema = object({{"timestamp", object({{"sec", {{"type", "integer"}}}, {"nsec", {{"type", "integer"}}}})},
                        {"mapping", {{"type", "string"}}},
                        {"frame", {{"type", "integer"}}},
                        {"contacts", {{"type", "integer"}}},
                        {"max_depth_m", number()},
                        {"limit_excess_rad", number()}});
  schema["title"] = "egotwin.AuditFigures";
  return schema;
}

void num(std::string& s, double v) {
  char b[32];
  const auto r = std::to_chars(b, b + sizeof b, v);
  s.append(b, r.ptr);
}
void stamp(std::string& s, double t) {
  const auto ns = static_cast<unsigned long long>(t > 0 ? std::llround(t * 1e9) : 0);
  s += "{\"sec\":" + std::to_string(ns / 1000000000ull) + ",\"nsec\":" + std::to_string(ns % 1000000000ull) + "}";
}

}  // namespace

AuditMcap::AuditMcap(const std::string& path, std::shared_ptr<const twin::RobotModel> model)
    : model_(model), mcap_(path, std::move(model)) {}

void AuditMcap::add(const AuditedFrame& a) {
  if (a.mapping_index == 0) mcap_.add(a.frame);  // the robot, posed in the first mapping's targets
  auto it = channels_.find(a.mapping);
  if (it == channels_.end()) {
    Channels c;
    c.contacts = mcap_.channel("/audit/" + a.mapping + "/contacts", "foxglove.SceneUpdate", sceneUpdateSchema());
    c.figures = mcap_.channel("/audit/" + a.mapping + "/figures", "egotwin.AuditFigures", figuresSchema());
    it = channels_.emplace(a.mapping, c).first;
  }
  const double t = a.frame.t;
  std::size_t overlapping = 0;
  buffer_.clear();
  buffer_ += "{\"deletions\":[],\"entities\":[{\"timestamp\":";
  stamp(buffer_, t);
  buffer_ += ",\"frame_id\":" + json(model_->link_name[0]).dump() +
             ",\"id\":\"contacts\",\"lifetime\":{\"sec\":0,\"nsec\":0},\"frame_locked\":false,\"metadata\":[],"
             "\"arrows\":[],\"cubes\":[],\"spheres\":[";
  for (const twin::LinkPairDistance& d : a.contacts) {
    if (d.distance >= 0) continue;
    const Eigen::Vector3d p = 0.5 * (d.p_a + d.p_b);
    const double size = std::max(0.002, -d.distance);  // m
    if (overlapping++) buffer_ += ',';
    buffer_ += "{\"pose\":{\"position\":{\"x\":";
    num(buffer_, p.x());
    buffer_ += ",\"y\":";
    num(buffer_, p.y());
    buffer_ += ",\"z\":";
    num(buffer_, p.z());
    buffer_ += "},\"orientation\":{\"x\":0,\"y\":0,\"z\":0,\"w\":1}},\"size\":{\"x\":";
    num(buffer_, size);
    buffer_ += ",\"y\":";
    num(buffer_, size);
    buffer_ += ",\"z\":";
    num(buffer_, size);
    buffer_ += "},\"color\":{\"r\":1,\"g\":0,\"b\":0,\"a\":0.8}}";
  }
  buffer_ += "],\"cylinders\":[],\"lines\":[],\"triangles\":[],\"texts\":[],\"models\":[]}]}";
  mcap_.write(it->second.contacts, t, buffer_);

  buffer_.clear();
  buffer_ += "{\"timestamp\":";
  stamp(buffer_, t);
  buffer_ += ",\"mapping\":" + json(a.mapping).dump() + ",\"frame\":" + std::to_string(a.frame.index) +
             ",\"contacts\":" + std::to_string(overlapping) + ",\"max_depth_m\":";
  num(buffer_, a.max_depth);
  buffer_ += ",\"limit_excess_rad\":";
  num(buffer_, a.limit_excess);
  buffer_ += "}";
  mcap_.write(it->second.figures, t, buffer_);
}

void AuditMcap::close() { mcap_.close(); }

}  // namespace egotwin::replay
