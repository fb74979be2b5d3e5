// Simplified levels of detail for rendering, GL-free: meshoptimizer's
// edge-collapse simplifier (meshopt_simplify) per mesh part, after welding
// duplicate vertices (STL and COLLADA files repeat a vertex per face).
//
// Ports: in  a TriangleMesh, a target ratio, a minimum triangle count and an
//            error bound;
//        out a new TriangleMesh with the same parts and colours, fewer triangles.
// Called by render::Renderer at a mesh's first upload, and the benchmark.
// Collision and kinematics keep the full meshes.
#pragma once

#include <cstddef>
#include <memory>

#include "twin/mesh.h"

namespace egotwin::render {

struct LodOptions {
  double ratio = 0.25;               // triangles kept, of the original
  std::size_t min_triangles = 64;    // per mesh, never simplified below
  double max_error = 0.01;           // relative to the mesh's extent (meshoptimizer's target_error)
};

// The mesh with vertices that share a position merged (same triangles,
// fewer vertices to transform). The renderer uploads every mesh welded.
std::shared_ptr<const twin::TriangleMesh> weldMesh(const twin::TriangleMesh& mesh);

// The mesh itself (same pointer) when ratio >= 1 or it is already small.
std::shared_ptr<const twin::TriangleMesh> simplifyMesh(
    const std::shared_ptr<const twin::TriangleMesh>& mesh, const LodOptions& options);

}  // namespace egotwin::render
