// A robot's collision geometry as SelfCollision checks it (internal to
// twin/): per link its convex pieces (URDF primitives, a cylinder capped by
// two spheres fused into one capsule, a mesh as its decomposition's hulls
// or its one hull), each with a bounding sphere and box; per link a sphere
// around all its pieces and, where pieces may stand off the meshes, the
// meshes themselves under a triangle tree.
//
// Ports: in  RobotModel (link collisions), SelfCollisionOptions;
//        out CollisionGeometry (immutable once built), build statistics.
// Called by SelfCollision's constructor; decompositions come from
// twin/decomposition_cache.h, several meshes at once on the machine's cores.
#pragma once

#include <Eigen/Geometry>

#include <memory>
#include <vector>

#include "twin/geometry/convex_shape.h"
#include "twin/geometry/mesh_tree.h"
#include "twin/robot_model.h"
#include "twin/self_collision.h"

namespace egotwin::twin {

// A convex piece's hull with, where a decomposition made it, per triangle
// how far its face stands off the mesh (m, sampled), the faces' planes and
// the most over faces off cut planes.
struct PieceHull {
  geometry::SupportHull support;
  std::vector<double> triangle_deviation;
  std::vector<Eigen::Vector4d> triangle_plane;  // unit normal, offset (m)
  double deviation = 0;
  bool measured = false;
};

// How far the hull stands off its mesh at a point of its boundary (piece
// frame), as the decomposition sampled it: each face the point lies on
// bounds it, the least of them (the piece's most where it is on none).
double deviationAt(const PieceHull& h, const Eigen::Vector3d& p);

// One convex piece of a link, with its bounds in the link frame.
struct Piece {
  geometry::ConvexShape shape;
  Eigen::Isometry3d X_LG = Eigen::Isometry3d::Identity();  // piece frame in the link frame
  const PieceHull* hull = nullptr;                          // convex pieces
  Eigen::Vector3d centre_L = Eigen::Vector3d::Zero();       // bounding sphere's centre, link frame
  double bound = 0;                                         // m, its radius
  // A box around it, in the piece frame: centre and half extents (m).
  Eigen::Vector3d box_centre = Eigen::Vector3d::Zero(), box_half = Eigen::Vector3d::Zero();
};

struct CollisionGeometry {
  std::vector<std::unique_ptr<PieceHull>> hulls;           // what the pieces point to
  std::vector<std::vector<Piece>> pieces;                  // per link
  std::vector<std::vector<CollisionPiece>> public_pieces;  // per link
  // Per link: its meshes' triangles, where its pieces may stand off them
  // (null otherwise, or without exact_meshes).
  std::vector<std::unique_ptr<geometry::MeshTree>> exact;
  SelfCollisionBuildStats stats;
  // Per link: a sphere around all its pieces (link frame), and the link a
  // hand's pair motion is measured from (its mount's root; -1 outside hands).
  std::vector<Eigen::Vector3d> centre_L;
  std::vector<double> radius;
  std::vector<int> hand_root;
  // Per link: a box around all its pieces, along the link frame's axes
  // (centre and half extents, m): tighter than the sphere for long links.
  std::vector<Eigen::Vector3d> box_centre_L, box_half_L;
};

// Throws what the decomposition or its cache throws.
CollisionGeometry buildCollisionGeometry(const RobotModel& model, const SelfCollisionOptions& options);

}  // namespace egotwin::twin
