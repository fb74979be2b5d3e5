// Self-collision of a robot's own collision geometry: signed distances
// between link pairs at a configuration, with Bullet's GJK/EPA on convex
// pieces (one per URDF <collision>: a mesh's convex hull or a primitive).
//
// Ports: in  RobotModel, link poses from forwardKinematics();
//        out per link pair: signed distance (negative: penetration depth)
//            and the nearest points, in the root frame.
// Called by the collision audit, the embedded-model checks and the server's
// live warnings. Bullet headers stay in the .cc.
#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <utility>
#include <vector>

#include "twin/kinematics.h"
#include "twin/robot_model.h"

namespace egotwin::twin {

struct LinkPairDistance {
  int link_a = -1, link_b = -1;
  double distance = 0;  // m; < 0 when the pieces overlap (penetration depth)
  Eigen::Vector3d p_a = Eigen::Vector3d::Zero();  // nearest point on a, root frame
  Eigen::Vector3d p_b = Eigen::Vector3d::Zero();  // nearest point on b, root frame
};

class SelfCollision {
 public:
  // Pairs checked: every two links with collision geometry, except links of
  // one rigid body (joined by fixed joints) and links of two rigid bodies
  // joined by one movable joint: their pieces meet at the joint by design
  // (MuJoCo's parent-child filter).
  explicit SelfCollision(std::shared_ptr<const RobotModel> model);
  ~SelfCollision();
  SelfCollision(const SelfCollision&) = delete;
  SelfCollision& operator=(const SelfCollision&) = delete;

  const RobotModel& model() const { return *model_; }
  const std::vector<std::pair<int, int>>& pairs() const { return pairs_; }
  // Whether the pair is one that pairs() checks (in either order).
  bool checks(int link_a, int link_b) const;

  // Signed distance between two links' geometry, any two links with geometry.
  LinkPairDistance distance(const KinematicsData& data, int link_a, int link_b) const;
  // Every checked pair closer than `margin` (m), in pairs() order.
  std::vector<LinkPairDistance> closePairs(const KinematicsData& data, double margin = 0) const;

 private:
  struct Impl;
  std::shared_ptr<const RobotModel> model_;
  std::unique_ptr<Impl> impl_;
  std::vector<std::pair<int, int>> pairs_;
};

}  // namespace egotwin::twin
