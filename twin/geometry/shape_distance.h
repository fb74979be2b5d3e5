// Signed distance of two placed convex shapes: closed forms for sphere and
// capsule pairs (their cores are segments), GJK on the cores otherwise,
// EPA where the cores overlap, margins (the round shapes' radii) added on.
//
// Ports: in  two PlacedShapes, a threshold and a cap (m);
//        out ShapeDistance: the signed distance (m, < 0: penetration depth)
//            and nearest points (world), or only a lower bound where the
//            shapes are proven apart by more than the threshold or
//            overlapping by less than the cap allows.
// Called by twin/self_collision.cc for each pair of link pieces it measures.
#pragma once

#include <Eigen/Core>

#include <limits>

#include "twin/geometry/convex_shape.h"

namespace egotwin::twin::geometry {

struct ShapeDistance {
  bool exact = false;  // distance and points are set
  double distance = std::numeric_limits<double>::infinity();
  double lower = -std::numeric_limits<double>::infinity();  // m, a lower bound on the distance
  Eigen::Vector3d pa = Eigen::Vector3d::Zero(), pb = Eigen::Vector3d::Zero();
  // Where they overlap: the unit direction B must move along to part them
  // (pa - pb = -distance * normal).
  Eigen::Vector3d normal = Eigen::Vector3d::Zero();
};

// When the shapes are proven farther apart than `threshold` (m) only a
// lower bound comes back. `cap` is a distance the caller has already:
// overlapping shapes that are proven shallower than -cap skip EPA (only a
// bound comes back). `probe`, when given with a negative cap, is a unit
// direction to try first (another pair's contact normal): the depth along
// it bounds this pair's, often enough to skip GJK and EPA altogether.
ShapeDistance shapeDistance(const PlacedShape& A, const PlacedShape& B, double threshold, double cap,
                            const Eigen::Vector3d* probe = nullptr);

}  // namespace egotwin::twin::geometry
