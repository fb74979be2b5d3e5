// The embedded models' geometry, derived from a vendor link's meshes by our
// own code (docs/models.md): collision pieces from the project's convex
// decomposition, each hull simplified to a vertex budget; visual meshes
// simplified to a triangle budget. Part of egotwin-derive-model only.
//
// Ports: in  TriangleMesh (mesh frame, m), budgets;
//        out convex pieces (vertices, outward triangles, how far each stands
//            off), simplified visual parts; OBJ files.
// Called by scripts/derive_model.cc.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <memory>
#include <string>
#include <vector>

#include "twin/convex_decomposition.h"
#include "twin/mesh.h"

namespace egotwin::derive {

struct DerivedPiece {
  std::vector<Eigen::Vector3d> vertices;      // mesh frame, m
  std::vector<std::array<int, 3>> triangles;  // outward, into vertices
  double decomposition_deviation = 0;         // m: the decomposition's pieces off the mesh's solid (sampled, the mesh's most)
  // m: how far the simplified hull and the decomposed one stand off each
  // other (a vertex of either outside the other, by the faces' planes)
  double simplification_error = 0;
};

struct PieceOptions {
  twin::ConvexDecompositionOptions decomposition;
  // Neighbouring pieces are merged (into the hull of both) while the merge
  // that stands off them least stands off by at most merge_tolerance, or
  // while there are more than max_merged pieces.
  double merge_tolerance = 3e-4;  // m
  int max_merged = 1000;
  int max_vertices = 32;  // per piece
  std::string cache_dir;  // the decompositions' cache ("" = none)
};

// The mesh's convex pieces: its decomposition, pieces merged as the options
// allow (a link checked as fewer pieces costs less per pair), each hull reduced to at most
// max_vertices of its own vertices (a quadric-error edge collapse on the
// hull's surface, then the hull of what it keeps: never larger than the
// decomposed hull).
std::vector<DerivedPiece> collisionPieces(const twin::TriangleMesh& mesh, const PieceOptions& options);

// The mesh simplified to at most max_triangles (shared among its parts by
// their sizes), each part keeping its material colour.
std::shared_ptr<const twin::TriangleMesh> visualMesh(const std::shared_ptr<const twin::TriangleMesh>& mesh,
                                                     std::size_t max_triangles);

// One object of an OBJ file: its own vertices and triangles (into them).
struct ObjObject {
  std::string name;
  std::vector<Eigen::Vector3d> vertices;
  std::vector<std::array<int, 3>> triangles;
};

// Writes a Wavefront OBJ, positions and triangles only, one `o` per object
// (a link's convex pieces are one file: assimp reads each object as its own
// mesh, and PyBullet takes each as its own convex hull). Throws
// std::runtime_error naming the file when it cannot.
void writeObj(const std::string& path, const std::vector<ObjObject>& objects);

}  // namespace egotwin::derive
