// Private to twin/: conversions between Eigen and double-precision Bullet,
// and the convex hull of a mesh, shared by the Bullet world and the
// self-collision checker. Include only from .cc files that link Bullet.
#pragma once

#include <BulletCollision/CollisionShapes/btConvexHullShape.h>
#include <LinearMath/btTransform.h>

#include <Eigen/Geometry>

#include <memory>

#include "twin/mesh.h"

static_assert(sizeof(btScalar) == sizeof(double), "egotwin links Bullet's double-precision build");

namespace egotwin::twin::bullet {

inline btVector3 bt(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }
inline Eigen::Vector3d eig(const btVector3& v) { return {v.x(), v.y(), v.z()}; }
inline btMatrix3x3 bt(const Eigen::Matrix3d& m) {
  return {m(0, 0), m(0, 1), m(0, 2), m(1, 0), m(1, 1), m(1, 2), m(2, 0), m(2, 1), m(2, 2)};
}
inline btTransform bt(const Eigen::Isometry3d& X) {
  return btTransform(bt(Eigen::Matrix3d(X.linear())), bt(Eigen::Vector3d(X.translation())));
}
inline Eigen::Isometry3d eig(const btTransform& T) {
  Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
  const btMatrix3x3& b = T.getBasis();
  for (int r = 0; r < 3; ++r)
    for (int c = 0; c < 3; ++c) X.linear()(r, c) = b[r][c];
  X.translation() = eig(T.getOrigin());
  return X;
}

// The convex hull of every vertex of the mesh, in the mesh frame, with no
// margin: its surface is the hull's, not inflated.
inline std::unique_ptr<btConvexHullShape> convexHull(const TriangleMesh& mesh) {
  auto hull = std::make_unique<btConvexHullShape>();
  for (const auto& part : mesh.parts)
    for (const auto& v : part.vertices) hull->addPoint(btVector3(v.x(), v.y(), v.z()), false);
  hull->recalcLocalAabb();
  hull->optimizeConvexHull();
  hull->setMargin(0);
  return hull;
}

}  // namespace egotwin::twin::bullet
