// The scene to render, GL-free: drawable items (meshes or primitives) with a
// pose in the world, a colour and a segmentation id, and the table of
// segment names. Built from a model and its link poses by robotScene();
// other code appends its own items (task objects, human-hand capsules).
//
// Ports: in  RobotModel + KinematicsData (link poses X_WL), appended items;
//        out Scene, read by render::Renderer each frame.
// Called by the render command, the demo and the tests. A frame's new link
// poses go in through updateRobotPoses(), which rebuilds nothing: the
// renderer caches GPU buffers by mesh identity (the shared_ptr's target).
// W is whatever frame the poses are in: the robot's root link frame for
// robotScene().
#pragma once

#include <Eigen/Geometry>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "twin/kinematics.h"
#include "twin/mesh.h"
#include "twin/robot_model.h"

namespace egotwin::render {

enum class Shape { kMesh, kBox, kSphere, kCylinder, kCapsule };
const char* toString(Shape shape);

// Items without a colour of their own and meshes without a material.
inline constexpr twin::Rgba kDefaultGrey = {0.6f, 0.6f, 0.6f, 1.0f};

struct SceneItem {
  std::string name;  // for messages and debugging
  Shape shape = Shape::kMesh;
  std::shared_ptr<const twin::TriangleMesh> mesh;  // kMesh only; already scaled
  // box: full edge lengths; sphere: (r, r, r); cylinder: (r, r, length)
  // along z; capsule: (r, r, length between the two sphere centres) along z.
  // m. Unused for meshes.
  Eigen::Vector3d size = Eigen::Vector3d::Zero();
  Eigen::Isometry3d X_WI = Eigen::Isometry3d::Identity();  // the item in the world
  // Overrides every part's colour when set (a URDF material, a scene
  // object's colour); otherwise each mesh part's own material, else grey.
  std::optional<twin::Rgba> color;
  std::uint16_t segment = 0;  // index into Scene::segment_names; 0 is the background
  bool visible = true;
  // Items that follow a robot link: X_WI = X_WL[link] * X_LI on every
  // updateRobotPoses(). -1 for items placed in the world directly.
  int link = -1;
  Eigen::Isometry3d X_LI = Eigen::Isometry3d::Identity();
};

class Scene {
 public:
  Scene();  // segment 0, "background", only

  // A new segment id with this name (names need not be unique).
  std::uint16_t addSegment(const std::string& name);
  // The id of the first segment with this name, -1 if none.
  int findSegment(const std::string& name) const;
  // Appends an item and returns its index. Throws std::invalid_argument for a
  // mesh item without a mesh, a negative or non-finite size, or an unknown
  // segment id.
  std::size_t add(SceneItem item);

  std::vector<SceneItem> items;
  std::vector<std::string> segment_names;  // id -> name
};

// One item per visual of every link, at the link poses in `data`, with the
// link's segment id: segment 1 + link index, named after the link (so
// segment ids follow model.link_name). Colours: the URDF material's, else the
// mesh's DAE/OBJ materials per part, else kDefaultGrey.
Scene robotScene(const twin::RobotModel& model, const twin::KinematicsData& data);

// Moves every item that follows a link to its link's new pose.
void updateRobotPoses(Scene& scene, const twin::KinematicsData& data);

// The colour an item's mesh part is drawn in (part 0 for primitives).
twin::Rgba partColor(const SceneItem& item, std::size_t part);

// The camera's optical frame in the world: its frame's pose from FK.
// `camera` indexes model.cameras.
Eigen::Isometry3d cameraPose(const twin::RobotModel& model, const twin::KinematicsData& data,
                             int camera);

// A camera sits inside the link it is fixed to (the ZED Mini in the head's
// shell, a wrist camera on the flange): that link's items are hidden from
// its own views by setting them invisible before rendering it, and shown
// again after. `camera` indexes model.cameras.
void setCameraHousingVisible(Scene& scene, const twin::RobotModel& model, int camera, bool visible);

// Shared unit meshes for the primitives, scaled by the model matrix:
// box [-0.5, 0.5]^3, sphere of radius 1, cylinder of radius 1 and length 1
// along z (centred). Capsules are drawn as a cylinder and two spheres.
std::shared_ptr<const twin::TriangleMesh> unitMesh(Shape shape);

// The triangles an item draws (capsules: cylinder plus two spheres).
std::size_t itemTriangles(const SceneItem& item);

}  // namespace egotwin::render
