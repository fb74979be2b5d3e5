#include "twin/mesh.h"

#include <assimp/Importer.hpp>
#include <assimp/config.h>
#include <assimp/postprocess.h>
#include <assimp/scene.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <limits>

#include "twin/errors.h"

namespace egotwin::twin {

std::size_t TriangleMesh::triangleCount() const {
  std::size_t n = 0;
  for (const auto& p : parts) n += p.indices.size() / 3;
  return n;
}

std::size_t TriangleMesh::vertexCount() const {
  std::size_t n = 0;
  for (const auto& p : parts) n += p.vertices.size();
  return n;
}

std::pair<Eigen::Vector3f, Eigen::Vector3f> TriangleMesh::bounds() const {
  const float inf = std::numeric_limits<float>::infinity();
  Eigen::Vector3f lo = Eigen::Vector3f::Constant(inf), hi = Eigen::Vector3f::Constant(-inf);
  for (const auto& p : parts)
    for (const auto& v : p.vertices) {
      lo = lo.cwiseMin(v);
      hi = hi.cwiseMax(v);
    }
  return {lo, hi};
}

namespace {

void collect(const aiScene* scene, const aiNode* node, const aiMatrix4x4& parent,
             const Eigen::Vector3f& scale, std::map<unsigned, MeshPart>& by_material) {
  const aiMatrix4x4 transform = parent * node->mTransformation;
  for (unsigned k = 0; k < node->mNumMeshes; ++k) {
    const aiMesh* m = scene->mMeshes[node->mMeshes[k]];
    MeshPart& part = by_material[m->mMaterialIndex];
    const auto base = static_cast<std::uint32_t>(part.vertices.size());
    for (unsigned v = 0; v < m->mNumVertices; ++v) {
      const aiVector3D p = transform * m->mVertices[v];
      part.vertices.emplace_back(p.x * scale.x(), p.y * scale.y(), p.z * scale.z());
    }
    for (unsigned f = 0; f < m->mNumFaces; ++f) {
      const aiFace& face = m->mFaces[f];
      if (face.mNumIndices != 3) continue;  // points and lines left by triangulation
      for (int i = 0; i < 3; ++i) part.indices.push_back(base + face.mIndices[i]);
    }
  }
  for (unsigned c = 0; c < node->mNumChildren; ++c)
    collect(scene, node->mChildren[c], transform, scale, by_material);
}

// A Wavefront OBJ of positions and triangles only (`v x y z`, `f a b c`
// with 1-based indices, `o`, `g` and comments), as the embedded models'
// files are: read directly, as assimp would read it, in a fraction of the
// time. Anything else (normals, texture coordinates, polygons, materials)
// is assimp's: null.
std::shared_ptr<TriangleMesh> readPlainObj(const std::string& path, const Eigen::Vector3f& scale) {
  std::ifstream in(path);
  if (!in) return nullptr;
  MeshPart part;
  std::string line;
  while (std::getline(in, line)) {
    if (line.empty() || line[0] == '#' || line[0] == 'o' || line[0] == 'g') continue;
    std::istringstream fields(line.substr(1));
    if (line.rfind("v ", 0) == 0) {
      Eigen::Vector3f v;
      if (!(fields >> v.x() >> v.y() >> v.z())) return nullptr;
      part.vertices.push_back(v.cwiseProduct(scale));
    } else if (line.rfind("f ", 0) == 0) {
      long a, b, c;
      std::string rest;
      if (!(fields >> a >> b >> c) || (fields >> rest)) return nullptr;  // slashes, quads: assimp's
      const long n = static_cast<long>(part.vertices.size());
      for (long i : {a, b, c})
        if (i < 1 || i > n) return nullptr;
      part.indices.insert(part.indices.end(), {std::uint32_t(a - 1), std::uint32_t(b - 1), std::uint32_t(c - 1)});
    } else {
      return nullptr;
    }
  }
  if (part.indices.empty()) return nullptr;
  auto mesh = std::make_shared<TriangleMesh>();
  mesh->path = path;
  mesh->parts.push_back(std::move(part));
  return mesh;
}

}  // namespace

std::shared_ptr<const TriangleMesh> loadMesh(const std::string& path,
                                             const Eigen::Vector3d& scale) {
  if (!std::filesystem::is_regular_file(path))
    throw ModelError(path, "", "mesh file not found");
  if (std::filesystem::path(path).extension() == ".obj")
    if (auto mesh = readPlainObj(path, scale.cast<float>())) return mesh;
  Assimp::Importer importer;
  // URDF tools take COLLADA geometry in its own axes (the URDF origin places
  // it); assimp would otherwise rotate Z_UP files into Y-up.
  importer.SetPropertyBool(AI_CONFIG_IMPORT_COLLADA_IGNORE_UP_DIRECTION, true);
  const aiScene* scene = importer.ReadFile(
      path, aiProcess_Triangulate | aiProcess_JoinIdenticalVertices | aiProcess_SortByPType);
  if (scene == nullptr || scene->mRootNode == nullptr)
    throw ModelError(path, "", std::string("cannot read mesh: ") + importer.GetErrorString());

  std::map<unsigned, MeshPart> by_material;
  collect(scene, scene->mRootNode, aiMatrix4x4(), scale.cast<float>(), by_material);

  auto mesh = std::make_shared<TriangleMesh>();
  mesh->path = path;
  for (auto& [material_index, part] : by_material) {
    if (part.indices.empty()) continue;
    if (material_index < scene->mNumMaterials) {
      const aiMaterial* material = scene->mMaterials[material_index];
      // Formats without materials (STL) get assimp's grey "DefaultMaterial":
      // that is no colour of the file's own, so the URDF's colour applies.
      aiColor4D c;
      if (material->GetName() != aiString(AI_DEFAULT_MATERIAL_NAME) &&
          material->Get(AI_MATKEY_COLOR_DIFFUSE, c) == AI_SUCCESS)
        part.color = Rgba{c.r, c.g, c.b, c.a};
    }
    mesh->parts.push_back(std::move(part));
  }
  if (mesh->parts.empty()) throw ModelError(path, "", "mesh has no triangles");
  return mesh;
}

std::shared_ptr<const TriangleMesh> MeshCache::get(const std::string& path,
                                                   const Eigen::Vector3d& scale) {
  std::error_code ec;
  auto canonical = std::filesystem::weakly_canonical(path, ec);
  const std::string key_path = ec ? path : canonical.string();
  auto key = std::make_pair(key_path, std::array<double, 3>{scale.x(), scale.y(), scale.z()});
  auto it = meshes_.find(key);
  if (it != meshes_.end()) return it->second;
  auto mesh = loadMesh(path, scale);
  meshes_.emplace(std::move(key), mesh);
  return mesh;
}

}  // namespace egotwin::twin
