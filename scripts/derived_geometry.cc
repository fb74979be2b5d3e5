#include "scripts/derived_geometry.h"

#include <meshoptimizer.h>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "render/mesh_lod.h"
#include "twin/decomposition_cache.h"
#include "twin/geometry/convex_shape.h"

namespace egotwin::derive {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kNever = 1e300;

// How far p lies outside the hull: its largest excess over the faces'
// planes (exact where the nearest point is inside a face, less near edges).
double outside(const twin::geometry::SupportHull& h, const Vec3& p) {
  double worst = 0;
  for (const auto& t : h.triangles) {
    Vec3 n = (h.v[t[1]] - h.v[t[0]]).cross(h.v[t[2]] - h.v[t[0]]);
    if (n.squaredNorm() == 0) continue;
    n.normalize();
    worst = std::max(worst, n.dot(p - h.v[t[0]]));
  }
  return worst;
}

struct VolumeArea {
  double volume = 0, area = 0;
};
VolumeArea volumeArea(const twin::geometry::SupportHull& h) {
  VolumeArea out;
  const Vec3 o = h.v[0];
  for (const auto& t : h.triangles) {
    const Vec3 a = h.v[t[0]] - o, b = h.v[t[1]] - o, c = h.v[t[2]] - o;
    out.volume += a.dot(b.cross(c)) / 6;
    out.area += (b - a).cross(c - a).norm() / 2;
  }
  return out;
}

// The hull's faces moved out by `offset` (m): each vertex shifted so that
// its faces' planes move by it (least squares over the faces around it).
std::vector<Vec3> offsetHull(const twin::geometry::SupportHull& h, double offset) {
  std::vector<Eigen::Matrix3d> normal_sum(h.v.size(), Eigen::Matrix3d::Zero());
  std::vector<Vec3> rhs(h.v.size(), Vec3::Zero());
  for (const auto& t : h.triangles) {
    Vec3 n = (h.v[t[1]] - h.v[t[0]]).cross(h.v[t[2]] - h.v[t[0]]);
    if (n.squaredNorm() == 0) continue;
    n.normalize();
    for (int i : t) {
      normal_sum[i] += n * n.transpose();
      rhs[i] += offset * n;
    }
  }
  std::vector<Vec3> out;
  for (std::size_t i = 0; i < h.v.size(); ++i)
    out.push_back(h.v[i] + normal_sum[i].completeOrthogonalDecomposition().solve(rhs[i]));
  return out;
}

// The hull of at most max_vertices of the points' hull vertices (a
// quadric-error edge collapse on the hull's surface picks them), its faces
// then moved out by the volume it lost over its area: cutting the corners
// off a convex piece takes its surface inward, and contacts it should make
// would start late; the offset gives the volume back, spread evenly.
twin::geometry::SupportHull reducedHull(const std::vector<Vec3>& points, int max_vertices) {
  twin::geometry::SupportHull full = twin::geometry::supportHull(points);
  if (static_cast<int>(full.v.size()) <= max_vertices || full.triangles.empty()) return full;
  std::vector<Eigen::Vector3f> positions;
  for (const Vec3& v : full.v) positions.push_back(v.cast<float>());
  std::vector<unsigned> indices;
  for (const auto& t : full.triangles) indices.insert(indices.end(), t.begin(), t.end());
  // A closed triangulated hull with V vertices has 2V - 4 faces; aim there,
  // then lower the aim until the kept vertices' hull fits the budget.
  std::size_t target = 3 * static_cast<std::size_t>(2 * max_vertices - 4);
  for (;;) {
    std::vector<unsigned> kept(indices.size());
    kept.resize(meshopt_simplify(kept.data(), indices.data(), indices.size(), positions[0].data(),
                                 positions.size(), sizeof(Eigen::Vector3f), target, 1.0f, 0, nullptr));
    std::vector<bool> used(full.v.size(), false);
    for (unsigned i : kept) used[i] = true;
    std::vector<Vec3> subset;
    for (std::size_t i = 0; i < full.v.size(); ++i)
      if (used[i]) subset.push_back(full.v[i]);
    twin::geometry::SupportHull h = twin::geometry::supportHull(subset);
    if (static_cast<int>(h.v.size()) <= max_vertices && !h.triangles.empty()) {
      const VolumeArea before = volumeArea(full), after = volumeArea(h);
      if (after.area <= 0 || before.volume <= after.volume) return h;
      twin::geometry::SupportHull grown = twin::geometry::supportHull(offsetHull(h, (before.volume - after.volume) / after.area));
      if (grown.v.size() <= static_cast<std::size_t>(max_vertices) && !grown.triangles.empty()) return grown;
      return h;
    }
    if (target <= 12) return full;  // a tetrahedron is as far as it goes
    target = std::max<std::size_t>(12, (target * 9 / 10) / 3 * 3);
  }
}

// How far the hull of a and b stands off them (m): over sample points of
// its faces (centroids and points halfway to the corners), the least of
// their distances outside either piece, by the faces' planes.
double mergeCost(const twin::geometry::SupportHull& a, const twin::geometry::SupportHull& b,
                 const twin::geometry::SupportHull& merged) {
  double worst = 0;
  for (const auto& t : merged.triangles) {
    const Vec3 c = (merged.v[t[0]] + merged.v[t[1]] + merged.v[t[2]]) / 3;
    const Vec3 samples[4] = {c, (c + merged.v[t[0]]) / 2, (c + merged.v[t[1]]) / 2, (c + merged.v[t[2]]) / 2};
    for (const Vec3& p : samples) {
      const double d = std::min(outside(a, p), outside(b, p));
      if (d > worst) worst = d;
    }
  }
  return worst;
}

// Greedy bottom-up merging: the cheapest pair first, until the cheapest
// costs more than the tolerance and the count is within the cap.
std::vector<std::vector<Vec3>> mergePieces(std::vector<std::vector<Vec3>> pieces, const PieceOptions& options) {
  std::vector<twin::geometry::SupportHull> hulls;
  for (const auto& p : pieces) hulls.push_back(twin::geometry::supportHull(p));
  const std::size_t n = pieces.size();
  // cost[i][j] of merging i and j (i < j); alive pieces only.
  std::vector<std::vector<double>> cost(n, std::vector<double>(n, kNever));
  std::vector<bool> alive(n, true);
  auto price = [&](std::size_t i, std::size_t j) {
    if (hulls[i].triangles.empty() || hulls[j].triangles.empty()) return kNever;
    std::vector<Vec3> both = pieces[i];
    both.insert(both.end(), pieces[j].begin(), pieces[j].end());
    return mergeCost(hulls[i], hulls[j], twin::geometry::supportHull(both));
  };
  for (std::size_t i = 0; i < n; ++i)
    for (std::size_t j = i + 1; j < n; ++j) cost[i][j] = price(i, j);
  for (std::size_t count = n; count > 1; --count) {
    std::size_t bi = 0, bj = 0;
    double best = kNever;
    for (std::size_t i = 0; i < n; ++i)
      for (std::size_t j = i + 1; j < n; ++j)
        if (alive[i] && alive[j] && cost[i][j] < best) best = cost[i][j], bi = i, bj = j;
    if (best == kNever || (best > options.merge_tolerance && count <= static_cast<std::size_t>(options.max_merged)))
      break;
    pieces[bi].insert(pieces[bi].end(), pieces[bj].begin(), pieces[bj].end());
    hulls[bi] = twin::geometry::supportHull(pieces[bi]);
    pieces[bi] = hulls[bi].v;  // only the hull's vertices matter from here on
    alive[bj] = false;
    for (std::size_t k = 0; k < n; ++k)
      if (alive[k] && k != bi) cost[std::min(k, bi)][std::max(k, bi)] = price(std::min(k, bi), std::max(k, bi));
  }
  std::vector<std::vector<Vec3>> out;
  for (std::size_t i = 0; i < n; ++i)
    if (alive[i]) out.push_back(std::move(pieces[i]));
  return out;
}

}  // namespace

std::vector<DerivedPiece> collisionPieces(const twin::TriangleMesh& mesh, const PieceOptions& options) {
  const twin::ConvexDecomposition d = twin::cachedDecomposition(mesh, options.decomposition, options.cache_dir);
  std::vector<std::vector<Vec3>> merged;
  double deviation = 0;
  for (const twin::ConvexPiece& piece : d.pieces) {
    if (piece.vertices.size() < 4) continue;
    merged.push_back(piece.vertices);
    deviation = std::max(deviation, piece.deviation);
  }
  merged = mergePieces(std::move(merged), options);
  std::vector<DerivedPiece> out;
  for (const auto& vertices : merged) {
    // The file holds micrometres: the hull is taken of the rounded points,
    // so its faces are the file's own and every vertex lies on or below them.
    std::vector<Vec3> rounded;
    for (const Vec3& v : reducedHull(vertices, options.max_vertices).v) rounded.push_back((v * 1e6).array().round() / 1e6);
    const twin::geometry::SupportHull h = twin::geometry::supportHull(rounded);
    if (h.triangles.empty()) continue;  // flat: nothing a hull file can hold
    DerivedPiece p;
    p.vertices = h.v;
    p.triangles = h.triangles;
    p.decomposition_deviation = deviation;
    // Two-sided: the merged hull's vertices outside the piece, and the
    // piece's outside the merged hull.
    const twin::geometry::SupportHull before = twin::geometry::supportHull(vertices);
    for (const Vec3& v : before.v) p.simplification_error = std::max(p.simplification_error, outside(h, v));
    for (const Vec3& v : h.v) p.simplification_error = std::max(p.simplification_error, outside(before, v));
    out.push_back(std::move(p));
  }
  return out;
}

std::shared_ptr<const twin::TriangleMesh> visualMesh(const std::shared_ptr<const twin::TriangleMesh>& mesh,
                                                     std::size_t max_triangles) {
  const std::size_t total = mesh->triangleCount();
  render::LodOptions lod;
  lod.ratio = total <= max_triangles ? 1.0 : static_cast<double>(max_triangles) / total;
  lod.min_triangles = std::min<std::size_t>(max_triangles, 64);
  lod.max_error = 1.0;  // the budget decides, not an error bound
  return render::weldMesh(*render::simplifyMesh(mesh, lod));
}

namespace {
// Metres to the micrometre, without trailing zeros.
std::string micrometres(double v) {
  char text[32];
  std::snprintf(text, sizeof text, "%.6f", v);
  std::string s = text;
  while (s.back() == '0') s.pop_back();
  if (s.back() == '.') s.pop_back();
  if (s == "-0") s = "0";
  return s;
}
}  // namespace

void writeObj(const std::string& path, const std::vector<ObjObject>& objects) {
  std::ofstream out(path);
  int base = 1;  // OBJ indices count from 1 over the whole file
  for (const ObjObject& o : objects) {
    out << "o " << o.name << '\n';
    for (const Vec3& v : o.vertices) out << "v " << micrometres(v.x()) << ' ' << micrometres(v.y()) << ' ' << micrometres(v.z()) << '\n';
    for (const auto& t : o.triangles) out << "f " << t[0] + base << ' ' << t[1] + base << ' ' << t[2] + base << '\n';
    base += static_cast<int>(o.vertices.size());
  }
  out.close();
  if (!out) throw std::runtime_error("cannot write " + path);
}

}  // namespace egotwin::derive
