// Self-collision of a robot's own collision geometry: signed distances
// between link pairs at a configuration. Each URDF <collision> is one or
// more convex pieces: a primitive (a cylinder with a sphere of its radius
// on each end is one capsule), or a mesh's convex decomposition (or its one
// hull); closed forms for sphere and capsule pairs, GJK and EPA otherwise,
// bounding spheres and boxes first. Where decomposed pieces may stand off
// their meshes near a pair's nearest points, the meshes' triangles settle it.
//
// Ports: in  RobotModel, link poses from forwardKinematics(), options
//            (decomposition on or off, piece budget, cache folder, settling
//            on the meshes), a per-stream CollisionCache;
//        out per link pair: signed distance (negative: penetration depth)
//            and the nearest points, in the root frame.
// Called by the collision audit, the embedded-model checks and the server's
// live warnings. Mesh decompositions come from twin/convex_decomposition.h,
// read from its disk cache (twin/decomposition_cache.h) after the first
// build; the pieces are built in twin/collision_geometry.cc, the distances
// by twin/geometry/ (GJK/EPA, closed forms, mesh trees).
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include "twin/convex_decomposition.h"
#include "twin/kinematics.h"
#include "twin/robot_model.h"

namespace egotwin::twin {

struct LinkPairDistance {
  int link_a = -1, link_b = -1;
  double distance = 0;  // m; < 0 when the pieces overlap (penetration depth)
  Eigen::Vector3d p_a = Eigen::Vector3d::Zero();  // nearest point on a, root frame
  Eigen::Vector3d p_b = Eigen::Vector3d::Zero();  // nearest point on b, root frame
};

struct SelfCollisionOptions {
  // Meshes as a few convex pieces (a decomposition that follows their
  // concave parts) rather than one hull each. Primitives are unaffected.
  bool decompose_meshes = true;
  ConvexDecompositionOptions decomposition;  // piece budget and tolerance per mesh
  // Where decompositions are kept between runs: "" = the default folder
  // (defaultDecompositionCacheDir(), twin/decomposition_cache.h);
  // disk_cache = false keeps none.
  bool disk_cache = true;
  std::string cache_dir;
  // With decomposed meshes: a pair whose pieces may stand off the meshes
  // by more than 0.05 mm at its nearest points, or that overlap by less
  // than they may stand off, is settled on the meshes' own triangles (a
  // tree of bounding spheres, exact triangle distances): its distance is
  // then the meshes' distance, and it is in contact only where they cross.
  bool exact_meshes = true;
};

// One convex piece of a link's geometry, as it is checked. Spheres and
// capsules are a core (a point, a segment along z) swept by a radius; a
// URDF cylinder with a sphere of its radius on each end is one capsule
// between the spheres' centres (within 1 um of that union where the
// file's rounded figures put a sphere a little off the end).
struct CollisionPiece {
  enum class Shape { kSphere, kCapsule, kBox, kCylinder, kConvex };
  Shape shape = Shape::kSphere;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // piece frame in the link frame
  double radius = 0;       // m: sphere, capsule, cylinder
  double half_length = 0;  // m: capsule core and cylinder, along the piece's z
  Eigen::Vector3d half_extents = Eigen::Vector3d::Zero();  // m: box, along the piece's axes
  std::vector<Eigen::Vector3d> vertices;                   // m, piece frame: convex (its hull's vertices)
  std::vector<std::array<int, 3>> triangles;               // convex: the hull's faces, outward, into vertices
};

// What building the pieces took.
struct SelfCollisionBuildStats {
  int meshes = 0;           // distinct meshes among the links' collisions
  int decomposed = 0;       // of those, decomposed in this build
  int from_cache = 0;       // of those, read from the disk cache
  double max_deviation = 0;  // m: the farthest any mesh's pieces stand off it
};

// Temporal coherence for one stream of frames (teleop moves little from
// one frame to the next): per pair, a lower bound on its distance and how
// far its links had moved when that bound was taken. A pair whose bound,
// less the motion since, stays above the margin is skipped; any pair that
// could be closer is measured exactly, so results equal an uncached check.
// Intra-hand pairs count motion relative to their hand's root link, so a
// moving arm does not wake a still hand's finger pairs.
class CollisionCache {
 public:
  CollisionCache() = default;

 private:
  friend class SelfCollision;
  const void* owner = nullptr;  // the pair list it was built for
  // Per pair: its lower bound plus its links' motion sums when the bound
  // was taken (m; -inf: unknown), and whether both links are one hand's.
  std::vector<double> key;
  std::vector<unsigned char> same_hand;
  // Per link: last pose and summed motion bound (m), in the world and
  // relative to the link's hand root (the same outside hands).
  std::vector<Eigen::Isometry3d> last_world, last_hand;
  std::vector<double> motion_world, motion_hand;
  std::vector<int> links;  // the links the pair list names, with pieces
  bool world_motion = false;  // some pair is not within one hand: world motion is tracked
  bool primed = false;
};

class SelfCollision {
 public:
  // Pairs checked: every two links with collision geometry, except links of
  // one rigid body (joined by fixed joints) and links of two rigid bodies
  // joined by one movable joint: their pieces meet at the joint by design
  // (MuJoCo's parent-child filter).
  explicit SelfCollision(std::shared_ptr<const RobotModel> model, const SelfCollisionOptions& options = {});
  ~SelfCollision();
  SelfCollision(const SelfCollision&) = delete;
  SelfCollision& operator=(const SelfCollision&) = delete;

  const RobotModel& model() const { return *model_; }
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  // Whether the pair is one that pairs() checks (in either order).
  bool checks(int link_a, int link_b) const;
  // A link's convex pieces (empty for a link without collision geometry).
  const std::vector<CollisionPiece>& pieces(int link) const;
  const SelfCollisionBuildStats& buildStats() const;

  // Signed distance between two links' geometry, any two links with geometry.
  LinkPairDistance distance(const KinematicsData& data, int link_a, int link_b) const;
  // Every checked pair closer than `margin` (m), in pairs() order.
  std::vector<LinkPairDistance> closePairs(const KinematicsData& data, double margin = 0) const;
  // The same over a given list of pairs, appended to `close` (cleared first).
  // With a cache, frames of one stream skip pairs that cannot have come
  // within the margin (the cache is tied to this pair list).
  void closePairs(const KinematicsData& data, const std::vector<std::pair<int, int>>& pairs, double margin,
                  std::vector<LinkPairDistance>& close, CollisionCache* cache = nullptr) const;

 private:
  struct Impl;
  bool settle(const KinematicsData& data, int a, int b, double cutoff, int wa, int wb, LinkPairDistance& d) const;
  std::shared_ptr<const RobotModel> model_;
  std::unique_ptr<Impl> impl_;
  std::vector<std::pair<int, int>> pairs_;
};

}  // namespace egotwin::twin
