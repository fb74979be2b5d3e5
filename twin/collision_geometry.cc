#include "twin/collision_geometry.h"

#include <algorithm>
#include <atomic>
#include <cmath>
#include <exception>
#include <limits>
#include <map>
#include <mutex>
#include <string>
#include <thread>
#include <utility>

#include "twin/decomposition_cache.h"
#include "twin/geometry/union_find.h"

namespace egotwin::twin {
namespace {

using Vec3 = Eigen::Vector3d;
using Shape = geometry::ShapeKind;

// m: how far a capsule may stand off the cylinder-and-two-spheres union it
// replaces (a sphere a little off the cylinder's end).
constexpr double kCapsuleFit = 1e-6;
// m: a witness point this close to a hull face lies on it (GJK's points
// are combinations of the hull's own vertices).
constexpr double kOnFace = 1e-9;

// m: a mesh vertex this far above a face's plane still leaves the shell
// convex (files round their coordinates to a few micrometres at most).
constexpr double kConvexSlack = 1e-6;

// The mesh's shells (its triangles' connected parts, per part) as point
// sets, when every one of them is closed (each edge on two triangles) and
// convex: a mesh made of convex pieces (the embedded models' files, one
// object per piece) is taken as those pieces, exactly, with no
// decomposition. Empty otherwise (a file whose faces do not share their
// vertices, as STL's split by normal do, is never taken for pieces).
std::vector<std::vector<Vec3>> convexShells(const TriangleMesh& mesh) {
  std::vector<std::vector<Vec3>> shells;
  for (const MeshPart& part : mesh.parts) {
    const int n = static_cast<int>(part.vertices.size());
    geometry::UnionFind sets(n);
    for (std::size_t k = 0; k + 2 < part.indices.size(); k += 3) {
      sets.join(int(part.indices[k]), int(part.indices[k + 1]));
      sets.join(int(part.indices[k]), int(part.indices[k + 2]));
    }
    std::map<std::pair<unsigned, unsigned>, int> edges;
    for (std::size_t k = 0; k + 2 < part.indices.size(); k += 3)
      for (int e = 0; e < 3; ++e) {
        const unsigned u = part.indices[k + e], v = part.indices[k + (e + 1) % 3];
        ++edges[{std::min(u, v), std::max(u, v)}];
      }
    for (const auto& [edge, count] : edges)
      if (count != 2) return {};
    std::map<int, std::size_t> shell_of;  // representative -> index into shells
    std::vector<std::size_t> shell(n, 0);
    std::vector<bool> used(n, false);
    for (unsigned i : part.indices) used[i] = true;
    const std::size_t first = shells.size();
    for (int i = 0; i < n; ++i) {
      if (!used[i]) continue;
      const auto [it, added] = shell_of.emplace(sets.find(i), shells.size());
      if (added) shells.emplace_back();
      shell[i] = it->second;
      shells[it->second].push_back(part.vertices[i].cast<double>());
    }
    // Convex: every vertex of a shell on or below each of its faces' planes.
    for (std::size_t k = 0; k + 2 < part.indices.size(); k += 3) {
      const Vec3 a = part.vertices[part.indices[k]].cast<double>(), b = part.vertices[part.indices[k + 1]].cast<double>(),
                 c = part.vertices[part.indices[k + 2]].cast<double>();
      const Vec3 normal = (b - a).cross(c - a);
      const double area2 = normal.norm();
      if (area2 < 1e-14) continue;  // a sliver says nothing about the side
      const Vec3 n = normal / area2;
      for (const Vec3& v : shells[shell[part.indices[k]]])
        if (n.dot(v - a) > kConvexSlack) return {};
    }
    for (std::size_t s = first; s < shells.size(); ++s)
      if (shells[s].size() < 4) return {};
  }
  return shells;
}

CollisionPiece::Shape publicShape(Shape s) {
  switch (s) {
    case Shape::kSphere: return CollisionPiece::Shape::kSphere;
    case Shape::kCapsule: return CollisionPiece::Shape::kCapsule;
    case Shape::kBox: return CollisionPiece::Shape::kBox;
    case Shape::kCylinder: return CollisionPiece::Shape::kCylinder;
    case Shape::kConvex: break;
  }
  return CollisionPiece::Shape::kConvex;
}

// Builds one CollisionGeometry: decompositions first (all distinct meshes,
// in parallel), then each link's pieces.
class Builder {
 public:
  Builder(const SelfCollisionOptions& options, CollisionGeometry& out) : options_(options), g_(out) {}

  // Decompositions (and whether each came from the disk cache), made for
  // several meshes at once on the machine's cores.
  void decompose(const std::vector<const TriangleMesh*>& meshes);
  void addPieces(int link, const std::vector<Geometry>& geometry);

 private:
  const std::vector<const PieceHull*>& meshHulls(const TriangleMesh& mesh);
  // Capsules first: a cylinder with a sphere of its radius on each end's
  // centre; `used` marks the geometries they take.
  void addCapsules(int link, const std::vector<Geometry>& geometry, std::vector<bool>& used);
  void addMesh(int link, const Geometry& g);
  PieceHull& keep(std::unique_ptr<PieceHull> h) {
    g_.hulls.push_back(std::move(h));
    return *g_.hulls.back();
  }

  const SelfCollisionOptions& options_;
  CollisionGeometry& g_;
  std::map<const TriangleMesh*, std::vector<const PieceHull*>> mesh_hulls_;
  std::map<const TriangleMesh*, std::pair<ConvexDecomposition, bool>> decompositions_;
};

void Builder::decompose(const std::vector<const TriangleMesh*>& meshes) {
  const std::string dir = !options_.disk_cache      ? std::string()
                          : options_.cache_dir.empty() ? defaultDecompositionCacheDir()
                                                       : options_.cache_dir;
  std::vector<std::pair<ConvexDecomposition, bool>> out(meshes.size());
  std::atomic<std::size_t> next{0};
  std::exception_ptr failure;
  std::mutex failure_lock;
  auto work = [&] {
    for (std::size_t i; (i = next++) < meshes.size();) {
      try {
        bool from_cache = false;
        out[i].first = cachedDecomposition(*meshes[i], options_.decomposition, dir, &from_cache);
        out[i].second = from_cache;
      } catch (...) {
        std::lock_guard<std::mutex> lock(failure_lock);
        failure = std::current_exception();
      }
    }
  };
  const std::size_t threads = std::min<std::size_t>(meshes.size(), std::max(1u, std::thread::hardware_concurrency()));
  std::vector<std::thread> pool;
  for (std::size_t t = 1; t < threads; ++t) pool.emplace_back(work);
  work();
  for (auto& t : pool) t.join();
  if (failure) std::rethrow_exception(failure);
  for (std::size_t i = 0; i < meshes.size(); ++i) decompositions_.emplace(meshes[i], std::move(out[i]));
}

const std::vector<const PieceHull*>& Builder::meshHulls(const TriangleMesh& mesh) {
  auto it = mesh_hulls_.find(&mesh);
  if (it != mesh_hulls_.end()) return it->second;
  ++g_.stats.meshes;
  std::vector<const PieceHull*> out;
  auto plain = [&](const std::vector<Vec3>& points) {
    if (points.empty()) return;
    auto h = std::make_unique<PieceHull>();
    h->support = geometry::supportHull(points);
    out.push_back(&keep(std::move(h)));
  };
  const auto convex = convexShells(mesh);
  if (!convex.empty()) {
    for (const auto& shell : convex) plain(shell);
  } else if (options_.decompose_meshes) {
    if (decompositions_.find(&mesh) == decompositions_.end()) decompose({&mesh});
    const auto& [d, from_cache] = decompositions_.at(&mesh);
    ++(from_cache ? g_.stats.from_cache : g_.stats.decomposed);
    g_.stats.max_deviation = std::max(g_.stats.max_deviation, d.maxDeviation());
    for (const auto& p : d.pieces) {
      if (p.vertices.empty()) continue;
      if (p.triangles.empty()) {  // flat: no faces, no measure
        plain(p.vertices);
        continue;
      }
      auto h = std::make_unique<PieceHull>();
      h->support = geometry::supportHullFromFaces(p.vertices, p.triangles);
      h->triangle_deviation = p.triangle_deviation;
      const auto& v = h->support.v;
      for (const auto& t : h->support.triangles) {
        Vec3 n = (v[t[1]] - v[t[0]]).cross(v[t[2]] - v[t[0]]);
        if (n.squaredNorm() > 0) n.normalize();
        h->triangle_plane.emplace_back(n.x(), n.y(), n.z(), n.dot(v[t[0]]));
      }
      h->deviation = p.deviation;
      h->measured = true;
      out.push_back(&keep(std::move(h)));
    }
  } else {
    std::vector<Vec3> points;
    for (const auto& part : mesh.parts)
      for (const auto& v : part.vertices) points.push_back(v.cast<double>());
    plain(points);
  }
  return mesh_hulls_.emplace(&mesh, std::move(out)).first->second;
}

// URDF figures are rounded: a sphere may sit a little off the cylinder's
// end along its axis; where that changes the union by less than
// kCapsuleFit it is the same capsule.
void Builder::addCapsules(int link, const std::vector<Geometry>& geometry, std::vector<bool>& used) {
  auto sameRadius = [](double a, double b) { return std::abs(a - b) <= 1e-9 * std::max(a, b); };
  for (std::size_t i = 0; i < geometry.size(); ++i) {
    const Geometry& g = geometry[i];
    if (g.kind != GeometryKind::kCylinder) continue;
    const double r = g.size.x(), hl = g.size.z() / 2;
    const Vec3 axis = g.X_LG.linear().col(2), mid = g.X_LG.translation();
    int ends[2] = {-1, -1};
    double at[2] = {0, 0};  // the spheres' centres along the axis, m
    for (int e = 0; e < 2; ++e) {
      const double end = e == 0 ? -hl : hl;
      for (std::size_t j = 0; j < geometry.size(); ++j) {
        const Geometry& s = geometry[j];
        if (used[j] || j == i || s.kind != GeometryKind::kSphere || !sameRadius(s.size.x(), r) ||
            static_cast<int>(j) == ends[0])
          continue;
        const Vec3 c = s.X_LG.translation() - mid;
        const double along = c.dot(axis), off_axis = (c - along * axis).norm();
        const double shift = along - end;  // m; the union and the capsule differ by shift^2 / 2r
        if (off_axis <= 1e-9 && shift * shift / (2 * r) <= kCapsuleFit) {
          ends[e] = static_cast<int>(j);
          at[e] = along;
          break;
        }
      }
    }
    if (ends[0] < 0 || ends[1] < 0 || !(at[1] > at[0])) continue;
    used[i] = used[ends[0]] = used[ends[1]] = true;
    Piece p;
    p.shape.kind = Shape::kCapsule;
    p.X_LG = g.X_LG;
    p.X_LG.translation() = mid + axis * ((at[0] + at[1]) / 2);
    p.shape.radius = r;
    p.shape.half_length = (at[1] - at[0]) / 2;
    p.centre_L = p.X_LG.translation();
    p.bound = r + p.shape.half_length;
    p.box_half = Vec3(r, r, r + p.shape.half_length);
    g_.pieces[link].push_back(p);
  }
}

// A mesh's hulls, each bounded by a sphere and a box around its vertices.
void Builder::addMesh(int link, const Geometry& g) {
  for (const PieceHull* h : meshHulls(*g.mesh)) {
    Piece q;
    q.X_LG = g.X_LG;
    q.shape.kind = Shape::kConvex;
    q.shape.hull = &h->support;
    q.hull = h;
    Eigen::AlignedBox3d box;
    for (const Vec3& v : h->support.v) box.extend(v);
    const Vec3 c = box.center();
    double r = 0;
    for (const Vec3& v : h->support.v) r = std::max(r, (v - c).norm());
    q.centre_L = g.X_LG * c;
    q.bound = r;
    q.box_centre = c;
    q.box_half = box.sizes() / 2;
    g_.pieces[link].push_back(q);
  }
}

void Builder::addPieces(int link, const std::vector<Geometry>& geometry) {
  std::vector<bool> used(geometry.size(), false);
  addCapsules(link, geometry, used);
  for (std::size_t i = 0; i < geometry.size(); ++i) {
    if (used[i]) continue;
    const Geometry& g = geometry[i];
    Piece p;
    p.X_LG = g.X_LG;
    p.centre_L = g.X_LG.translation();
    switch (g.kind) {
      case GeometryKind::kMesh:
        if (g.mesh && g.mesh->vertexCount() > 0) addMesh(link, g);
        continue;
      case GeometryKind::kBox:
        p.shape.kind = Shape::kBox;
        p.shape.half = g.size / 2;
        p.bound = p.shape.half.norm();
        p.box_half = p.shape.half;
        break;
      case GeometryKind::kCylinder:
        p.shape.kind = Shape::kCylinder;
        p.shape.radius = g.size.x();
        p.shape.half_length = g.size.z() / 2;
        p.bound = std::hypot(p.shape.radius, p.shape.half_length);
        p.box_half = Vec3(p.shape.radius, p.shape.radius, p.shape.half_length);
        break;
      case GeometryKind::kSphere:
        p.shape.kind = Shape::kSphere;
        p.shape.radius = g.size.x();
        p.bound = p.shape.radius;
        p.box_half = Vec3::Constant(p.shape.radius);
        break;
    }
    g_.pieces[link].push_back(p);
  }
  for (const Piece& p : g_.pieces[link]) {
    CollisionPiece c;
    c.shape = publicShape(p.shape.kind);
    c.X_LG = p.X_LG;
    c.radius = p.shape.radius;
    c.half_length = p.shape.half_length;
    c.half_extents = p.shape.half;
    if (p.hull) c.vertices = p.hull->support.v, c.triangles = p.hull->support.triangles;
    g_.public_pieces[link].push_back(std::move(c));
  }
}

// Every link with measured mesh pieces keeps its triangles: a pair is
// settled on them where either side's pieces stand off.
void addExactMeshes(const RobotModel& m, CollisionGeometry& g) {
  const int nlinks = static_cast<int>(m.link_name.size());
  for (int l = 0; l < nlinks; ++l) {
    const bool measured = std::any_of(g.pieces[l].begin(), g.pieces[l].end(),
                                      [](const Piece& p) { return p.hull && p.hull->measured; });
    if (!measured) continue;
    auto tree = std::make_unique<geometry::MeshTree>();
    for (const auto& c : m.link_collisions[l]) {
      if (c.kind != GeometryKind::kMesh || !c.mesh) continue;
      for (const auto& part : c.mesh->parts)
        for (std::size_t k = 0; k + 2 < part.indices.size(); k += 3)
          tree->triangles.push_back({c.X_LG * part.vertices[part.indices[k]].cast<double>(),
                                     c.X_LG * part.vertices[part.indices[k + 1]].cast<double>(),
                                     c.X_LG * part.vertices[part.indices[k + 2]].cast<double>()});
    }
    if (tree->triangles.empty()) continue;
    tree->build();
    g.exact[l] = std::move(tree);
  }
}

// Per link, a sphere and a box around its pieces; per hand link, its hand's root.
void addLinkBounds(const RobotModel& m, CollisionGeometry& g) {
  const int nlinks = static_cast<int>(m.link_name.size());
  g.centre_L.assign(nlinks, Eigen::Vector3d::Zero());
  g.radius.assign(nlinks, 0.0);
  g.box_centre_L.assign(nlinks, Eigen::Vector3d::Zero());
  g.box_half_L.assign(nlinks, Eigen::Vector3d::Zero());
  g.hand_root.assign(nlinks, -1);
  for (int l = 0; l < nlinks; ++l) {
    const auto& ps = g.pieces[l];
    if (ps.empty()) continue;
    Eigen::Vector3d c = Eigen::Vector3d::Zero();
    for (const Piece& p : ps) c += p.centre_L;
    c /= static_cast<double>(ps.size());
    double r = 0;
    for (const Piece& p : ps) r = std::max(r, (p.centre_L - c).norm() + p.bound);
    g.centre_L[l] = c;
    g.radius[l] = r;
    // The pieces' boxes' corners, in the link frame.
    Eigen::AlignedBox3d box;
    for (const Piece& p : ps)
      for (int k = 0; k < 8; ++k) {
        const Eigen::Vector3d corner((k & 1 ? 1 : -1) * p.box_half.x(), (k & 2 ? 1 : -1) * p.box_half.y(),
                                     (k & 4 ? 1 : -1) * p.box_half.z());
        box.extend(p.X_LG * (p.box_centre + corner));
      }
    g.box_centre_L[l] = box.center();
    g.box_half_L[l] = box.sizes() / 2;
  }
  for (int l = 1; l < nlinks; ++l) {
    if (m.link_mount[l].empty()) continue;
    const int parent = m.link_parent[l];
    g.hand_root[l] = m.link_mount[parent] == m.link_mount[l] ? g.hand_root[parent] : l;
  }
}

}  // namespace

double deviationAt(const PieceHull& h, const Vec3& p) {
  double d = std::numeric_limits<double>::infinity();
  const auto& v = h.support.v;
  for (std::size_t t = 0; t < h.support.triangles.size(); ++t) {
    if (h.triangle_deviation[t] >= d) continue;
    const Eigen::Vector4d& plane = h.triangle_plane[t];
    if (std::abs(plane.head<3>().dot(p) - plane.w()) > kOnFace) continue;  // off its plane
    // Inside the triangle, to the same tolerance, by its edges' sides.
    const auto& tri = h.support.triangles[t];
    const Vec3 &a = v[tri[0]], &b = v[tri[1]], &c = v[tri[2]];
    const Vec3 n = plane.head<3>();
    if (n.dot((b - a).cross(p - a)) < -kOnFace * (b - a).norm() ||
        n.dot((c - b).cross(p - b)) < -kOnFace * (c - b).norm() ||
        n.dot((a - c).cross(p - c)) < -kOnFace * (a - c).norm())
      continue;
    d = h.triangle_deviation[t];
  }
  return std::isfinite(d) ? d : h.deviation;
}

CollisionGeometry buildCollisionGeometry(const RobotModel& m, const SelfCollisionOptions& options) {
  CollisionGeometry g;
  const int nlinks = static_cast<int>(m.link_name.size());
  g.pieces.resize(nlinks);
  g.public_pieces.resize(nlinks);
  g.exact.resize(nlinks);
  Builder builder(options, g);
  if (options.decompose_meshes) {  // every distinct mesh not made of convex pieces first, in parallel
    std::vector<const TriangleMesh*> meshes;
    for (int l = 0; l < nlinks; ++l)
      for (const auto& c : m.link_collisions[l])
        if (c.kind == GeometryKind::kMesh && c.mesh && c.mesh->vertexCount() > 0 &&
            std::find(meshes.begin(), meshes.end(), c.mesh.get()) == meshes.end() && convexShells(*c.mesh).empty())
          meshes.push_back(c.mesh.get());
    builder.decompose(meshes);
  }
  for (int l = 0; l < nlinks; ++l) builder.addPieces(l, m.link_collisions[l]);
  if (options.exact_meshes) addExactMeshes(m, g);
  addLinkBounds(m, g);
  return g;
}

}  // namespace egotwin::twin
