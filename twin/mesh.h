// Triangle meshes read with assimp (STL, COLLADA, OBJ, glTF/GLB).
//
// Ports: in  a mesh file path and a per-axis scale;
//        out TriangleMesh in the file's own frame, in metres (COLLADA <unit>
//            honoured), node transforms applied, one part per material.
// Called by the URDF loader, once per distinct (file, scale).
#pragma once

#include <Eigen/Core>

#include <array>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <vector>

namespace egotwin::twin {

using Rgba = std::array<float, 4>;

struct MeshPart {
  std::vector<Eigen::Vector3f> vertices;  // m, in the mesh frame
  std::vector<std::uint32_t> indices;     // 3 per triangle
  std::optional<Rgba> color;              // the file's diffuse material, if any
};

struct TriangleMesh {
  std::string path;  // the file it came from
  std::vector<MeshPart> parts;

  std::size_t triangleCount() const;
  std::size_t vertexCount() const;
  // Axis-aligned bounds of all vertices; (+inf, -inf) when empty.
  std::pair<Eigen::Vector3f, Eigen::Vector3f> bounds() const;
};

// Reads a mesh file; throws ModelError naming the file when it is missing or
// unreadable. `scale` multiplies each axis after node transforms.
std::shared_ptr<const TriangleMesh> loadMesh(const std::string& path,
                                             const Eigen::Vector3d& scale);

// Caches meshes by (canonical path, scale) so a mesh shared by links or
// loaded again is read once.
class MeshCache {
 public:
  std::shared_ptr<const TriangleMesh> get(const std::string& path, const Eigen::Vector3d& scale);

 private:
  std::map<std::pair<std::string, std::array<double, 3>>, std::shared_ptr<const TriangleMesh>>
      meshes_;
};

}  // namespace egotwin::twin
