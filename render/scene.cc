#include "render/scene.h"

#include <cmath>
#include <stdexcept>

namespace egotwin::render {

const char* toString(Shape shape) {
  switch (shape) {
    case Shape::kMesh: return "mesh";
    case Shape::kBox: return "box";
    case Shape::kSphere: return "sphere";
    case Shape::kCylinder: return "cylinder";
    case Shape::kCapsule: return "capsule";
  }
  return "?";
}

Scene::Scene() : segment_names{"background"} {}

std::uint16_t Scene::addSegment(const std::string& name) {
  if (segment_names.size() > 0xffff) throw std::invalid_argument("Scene: more than 65535 segments");
  segment_names.push_back(name);
  return static_cast<std::uint16_t>(segment_names.size() - 1);
}

int Scene::findSegment(const std::string& name) const {
  for (std::size_t i = 0; i < segment_names.size(); ++i)
    if (segment_names[i] == name) return static_cast<int>(i);
  return -1;
}

std::size_t Scene::add(SceneItem item) {
  const std::string what = "Scene item '" + item.name + "': ";
  if (item.shape == Shape::kMesh && !item.mesh) throw std::invalid_argument(what + "a mesh item without a mesh");
  if (item.shape != Shape::kMesh && !(item.size.allFinite() && (item.size.array() >= 0).all()))
    throw std::invalid_argument(what + "size must be finite and non-negative, got (" +
                                std::to_string(item.size.x()) + ", " + std::to_string(item.size.y()) +
                                ", " + std::to_string(item.size.z()) + ")");
  if (!item.X_WI.matrix().allFinite()) throw std::invalid_argument(what + "pose is not finite");
  if (item.segment >= segment_names.size())
    throw std::invalid_argument(what + "segment " + std::to_string(item.segment) + " unknown (the scene has " +
                                std::to_string(segment_names.size()) + ")");
  items.push_back(std::move(item));
  return items.size() - 1;
}

Scene robotScene(const twin::RobotModel& model, const twin::KinematicsData& data) {
  Scene scene;
  for (std::size_t l = 0; l < model.link_name.size(); ++l) {
    const std::uint16_t segment = scene.addSegment(model.link_name[l]);
    for (std::size_t k = 0; k < model.link_visuals[l].size(); ++k) {
      const twin::Geometry& g = model.link_visuals[l][k];
      SceneItem item;
      item.name = model.link_name[l] + "/visual " + std::to_string(k);
      item.segment = segment;
      item.link = static_cast<int>(l);
      item.X_LI = g.X_LG;
      item.X_WI = data.X_WL[l] * g.X_LG;
      item.color = g.color;
      switch (g.kind) {
        case twin::GeometryKind::kMesh:
          if (!g.mesh) continue;  // a mesh the loader could not read was warned about there
          item.shape = Shape::kMesh;
          item.mesh = g.mesh;
          break;
        case twin::GeometryKind::kBox:
          item.shape = Shape::kBox;
          item.size = g.size;
          break;
        case twin::GeometryKind::kSphere:
          item.shape = Shape::kSphere;
          item.size = g.size;
          break;
        case twin::GeometryKind::kCylinder:
          item.shape = Shape::kCylinder;
          item.size = g.size;
          break;
      }
      scene.add(std::move(item));
    }
  }
  return scene;
}

void updateRobotPoses(Scene& scene, const twin::KinematicsData& data) {
  for (SceneItem& item : scene.items)
    if (item.link >= 0) item.X_WI = data.X_WL.at(item.link) * item.X_LI;
}

twin::Rgba partColor(const SceneItem& item, std::size_t part) {
  if (item.color) return *item.color;
  if (item.shape == Shape::kMesh && item.mesh && part < item.mesh->parts.size() &&
      item.mesh->parts[part].color)
    return *item.mesh->parts[part].color;
  return kDefaultGrey;
}

Eigen::Isometry3d cameraPose(const twin::RobotModel& model, const twin::KinematicsData& data, int camera) {
  if (camera < 0 || camera >= static_cast<int>(model.cameras.size()))
    throw std::out_of_range("cameraPose: camera " + std::to_string(camera) + " of " +
                            std::to_string(model.cameras.size()));
  return data.X_WF.at(model.camera_frame[camera]);
}

namespace {

constexpr int kSegments = 24;  // around the axis
constexpr int kRings = 12;     // pole to pole

std::shared_ptr<twin::TriangleMesh> makeBox() {
  auto m = std::make_shared<twin::TriangleMesh>();
  m->path = "<unit box>";
  twin::MeshPart part;
  // Four vertices per face so the faces stay flat-shaded and apart.
  for (int axis = 0; axis < 3; ++axis)
    for (int sign : {-1, 1}) {
      const int a = (axis + 1) % 3, b = (axis + 2) % 3;
      const auto base = static_cast<std::uint32_t>(part.vertices.size());
      for (auto [s, t] : {std::pair{-1, -1}, {1, -1}, {1, 1}, {-1, 1}}) {
        Eigen::Vector3f v;
        v[axis] = 0.5f * sign;
        v[a] = 0.5f * s;
        v[b] = 0.5f * t * sign;  // keeps the winding outward on both signs
        part.vertices.push_back(v);
      }
      for (std::uint32_t i : {0u, 1u, 2u, 0u, 2u, 3u}) part.indices.push_back(base + i);
    }
  m->parts.push_back(std::move(part));
  return m;
}

std::shared_ptr<twin::TriangleMesh> makeSphere() {
  auto m = std::make_shared<twin::TriangleMesh>();
  m->path = "<unit sphere>";
  twin::MeshPart part;
  for (int r = 0; r <= kRings; ++r) {
    const double phi = M_PI * r / kRings;
    for (int s = 0; s < kSegments; ++s) {
      const double th = 2 * M_PI * s / kSegments;
      part.vertices.emplace_back(std::sin(phi) * std::cos(th), std::sin(phi) * std::sin(th), std::cos(phi));
    }
  }
  for (int r = 0; r < kRings; ++r)
    for (int s = 0; s < kSegments; ++s) {
      const std::uint32_t a = r * kSegments + s, b = r * kSegments + (s + 1) % kSegments;
      const std::uint32_t c = a + kSegments, d = b + kSegments;
      if (r > 0) part.indices.insert(part.indices.end(), {a, c, b});
      if (r < kRings - 1) part.indices.insert(part.indices.end(), {b, c, d});
    }
  m->parts.push_back(std::move(part));
  return m;
}

std::shared_ptr<twin::TriangleMesh> makeCylinder() {
  auto m = std::make_shared<twin::TriangleMesh>();
  m->path = "<unit cylinder>";
  twin::MeshPart part;
  for (float z : {-0.5f, 0.5f})
    for (int s = 0; s < kSegments; ++s) {
      const double th = 2 * M_PI * s / kSegments;
      part.vertices.emplace_back(std::cos(th), std::sin(th), z);
    }
  const std::uint32_t bottom = part.vertices.size();
  part.vertices.emplace_back(0, 0, -0.5f);
  part.vertices.emplace_back(0, 0, 0.5f);
  for (std::uint32_t s = 0; s < kSegments; ++s) {
    const std::uint32_t a = s, b = (s + 1) % kSegments, c = a + kSegments, d = b + kSegments;
    part.indices.insert(part.indices.end(), {a, b, d, a, d, c});
    part.indices.insert(part.indices.end(), {bottom, b, a});
    part.indices.insert(part.indices.end(), {bottom + 1, c, d});
  }
  m->parts.push_back(std::move(part));
  return m;
}

}  // namespace

std::shared_ptr<const twin::TriangleMesh> unitMesh(Shape shape) {
  static const std::shared_ptr<const twin::TriangleMesh> box = makeBox(), sphere = makeSphere(),
                                                         cylinder = makeCylinder();
  switch (shape) {
    case Shape::kBox: return box;
    case Shape::kSphere: return sphere;
    case Shape::kCylinder: return cylinder;
    default: throw std::invalid_argument(std::string("unitMesh: no unit mesh for ") + toString(shape));
  }
}

std::size_t itemTriangles(const SceneItem& item) {
  switch (item.shape) {
    case Shape::kMesh: return item.mesh ? item.mesh->triangleCount() : 0;
    case Shape::kCapsule:
      return unitMesh(Shape::kCylinder)->triangleCount() + 2 * unitMesh(Shape::kSphere)->triangleCount();
    default: return unitMesh(item.shape)->triangleCount();
  }
}

void setCameraHousingVisible(Scene& scene, const twin::RobotModel& model, int camera, bool visible) {
  const int link = model.frame_link.at(model.camera_frame.at(camera));
  for (auto& item : scene.items)
    if (item.link == link) item.visible = visible;
}

}  // namespace egotwin::render
