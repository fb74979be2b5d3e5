#include "render/mesh_lod.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cmath>

namespace egotwin::render {

namespace {

// Welds vertices that share a position (meshoptimizer's remap), so the
// simplifier sees connected surfaces rather than loose triangles.
twin::MeshPart weld(const twin::MeshPart& part) {
  std::vector<unsigned int> remap(part.vertices.size());
  const std::size_t unique =
      meshopt_generateVertexRemap(remap.data(), part.indices.data(), part.indices.size(),
                                  part.vertices.data(), part.vertices.size(), sizeof(Eigen::Vector3f));
  twin::MeshPart out;
  out.color = part.color;
  out.vertices.resize(unique);
  out.indices.resize(part.indices.size());
  meshopt_remapVertexBuffer(out.vertices.data(), part.vertices.data(), part.vertices.size(),
                            sizeof(Eigen::Vector3f), remap.data());
  meshopt_remapIndexBuffer(out.indices.data(), part.indices.data(), part.indices.size(), remap.data());
  return out;
}

}  // namespace

std::shared_ptr<const twin::TriangleMesh> weldMesh(const twin::TriangleMesh& mesh) {
  auto out = std::make_shared<twin::TriangleMesh>();
  out->path = mesh.path;
  for (const twin::MeshPart& part : mesh.parts)
    if (!part.indices.empty()) out->parts.push_back(weld(part));
  return out;
}

std::shared_ptr<const twin::TriangleMesh> simplifyMesh(const std::shared_ptr<const twin::TriangleMesh>& mesh,
                                                       const LodOptions& options) {
  const std::size_t total = mesh->triangleCount();
  if (options.ratio >= 1 || total <= options.min_triangles) return mesh;
  const std::size_t target =
      std::max(options.min_triangles, static_cast<std::size_t>(std::ceil(total * std::max(options.ratio, 0.0))));
  auto out = std::make_shared<twin::TriangleMesh>();
  out->path = mesh->path;
  for (const twin::MeshPart& original : mesh->parts) {
    twin::MeshPart part = weld(original);
    const std::size_t tris = part.indices.size() / 3;
    // Each part keeps its share of the target.
    const std::size_t part_target = std::max<std::size_t>(
        1, static_cast<std::size_t>(std::ceil(static_cast<double>(tris) * target / total)));
    if (tris > part_target) {
      std::vector<unsigned int> indices(part.indices.size());
      const std::size_t n = meshopt_simplify(indices.data(), part.indices.data(), part.indices.size(),
                                             part.vertices[0].data(), part.vertices.size(),
                                             sizeof(Eigen::Vector3f), part_target * 3,
                                             static_cast<float>(options.max_error), 0, nullptr);
      indices.resize(n);
      // Drop the vertices no triangle uses any more.
      std::vector<unsigned int> remap(part.vertices.size());
      const std::size_t used = meshopt_optimizeVertexFetchRemap(remap.data(), indices.data(), indices.size(),
                                                                part.vertices.size());
      std::vector<Eigen::Vector3f> vertices(used);
      meshopt_remapVertexBuffer(vertices.data(), part.vertices.data(), part.vertices.size(),
                                sizeof(Eigen::Vector3f), remap.data());
      meshopt_remapIndexBuffer(indices.data(), indices.data(), indices.size(), remap.data());
      part.vertices = std::move(vertices);
      part.indices.assign(indices.begin(), indices.end());
    }
    if (!part.indices.empty()) out->parts.push_back(std::move(part));
  }
  return out;
}

}  // namespace egotwin::render
