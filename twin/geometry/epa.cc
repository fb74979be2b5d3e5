#include "twin/geometry/epa.h"

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <utility>
#include <vector>

namespace egotwin::twin::geometry {
namespace {

using Vec3 = Eigen::Vector3d;
constexpr double kInf = std::numeric_limits<double>::infinity();
// m: EPA stops once the deepest face lies this close to the boundary of A - B
// (its depth is then that close to the true one: 0.1 um, far below what a
// collision audit reads).
constexpr double kEpaTolerance = 1e-7;

struct EpaVertex {
  Vec3 w, a, b;
};

// Each hull's last support vertex: the next query climbs from it (EPA's
// directions turn little from one face to the next).
struct Hints {
  int a = -1, b = -1;
};

// A point of the cores' Minkowski difference, farthest along d.
EpaVertex minkowski(const PlacedShape& A, const PlacedShape& B, const Vec3& d, Hints& h) {
  EpaVertex v;
  v.a = coreSupport(A, d, &h.a);
  v.b = coreSupport(B, -d, &h.b);
  v.w = v.a - v.b;
  return v;
}

// Grows a simplex that holds the origin into a tetrahedron that still does
// (searching along axes and normals), or false when A - B is flat.
bool encloseOrigin(std::vector<EpaVertex>& s, const PlacedShape& A, const PlacedShape& B, Hints& h) {
  switch (s.size()) {
    case 1:
      for (int axis = 0; axis < 3; ++axis)
        for (double sign : {1.0, -1.0}) {
          s.push_back(minkowski(A, B, sign * Vec3::Unit(axis), h));
          if ((s[1].w - s[0].w).squaredNorm() > 1e-24 && encloseOrigin(s, A, B, h)) return true;
          s.pop_back();
        }
      return false;
    case 2: {
      const Vec3 e = s[1].w - s[0].w;
      for (int axis = 0; axis < 3; ++axis) {
        const Vec3 p = e.cross(Vec3::Unit(axis));
        if (p.squaredNorm() < 1e-24) continue;
        for (double sign : {1.0, -1.0}) {
          s.push_back(minkowski(A, B, sign * p, h));
          if ((s[2].w - s[0].w).cross(e).squaredNorm() > 1e-30 && encloseOrigin(s, A, B, h)) return true;
          s.pop_back();
        }
      }
      return false;
    }
    case 3: {
      const Vec3 n = (s[1].w - s[0].w).cross(s[2].w - s[0].w);
      if (n.squaredNorm() < 1e-30) return false;
      for (double sign : {1.0, -1.0}) {
        s.push_back(minkowski(A, B, sign * n, h));
        if (std::abs((s[3].w - s[0].w).dot(n)) > 1e-21 && encloseOrigin(s, A, B, h)) return true;
        s.pop_back();
      }
      return false;
    }
    default: {
      const double det = (s[1].w - s[0].w).dot((s[2].w - s[0].w).cross(s[3].w - s[0].w));
      return std::abs(det) > 1e-30;
    }
  }
}

struct Face {
  std::array<int, 3> v;
  Vec3 n;
  double dist;
  bool alive;
};

// The polytope's faces, outward, each with its plane's distance from the origin.
class Polytope {
 public:
  Polytope(std::vector<EpaVertex>& verts, std::vector<Face>& faces, std::vector<std::pair<int, int>>& rim)
      : verts_(verts), faces_(faces), rim_(rim) {
    faces_.clear();
    inside_ = (verts_[0].w + verts_[1].w + verts_[2].w + verts_[3].w) / 4;
    add(0, 1, 2);
    add(0, 3, 1);
    add(0, 2, 3);
    add(1, 3, 2);
  }

  void add(int i, int j, int k) {
    Vec3 n = (verts_[j].w - verts_[i].w).cross(verts_[k].w - verts_[i].w);
    const double len = n.norm();
    if (!(len > 1e-30)) {
      faces_.push_back({{i, j, k}, Vec3::Zero(), kInf, true});
      return;
    }
    n /= len;
    if (n.dot(verts_[i].w - inside_) < 0) {
      n = -n;
      std::swap(j, k);
    }
    faces_.push_back({{i, j, k}, n, n.dot(verts_[i].w), true});
  }

  // The live face nearest the origin, -1 when none.
  int nearest() const {
    int best = -1;
    for (int f = 0; f < static_cast<int>(faces_.size()); ++f)
      if (faces_[f].alive && (best < 0 || faces_[f].dist < faces_[best].dist)) best = f;
    return best;
  }

  // Adds w: removes the faces it sees and closes the hole from its rim;
  // false when it sees none.
  bool expand(const EpaVertex& w) {
    const int iw = static_cast<int>(verts_.size());
    verts_.push_back(w);
    rim_.clear();
    for (auto& f : faces_) {
      if (!f.alive || !(f.n.dot(w.w) - f.dist > 1e-14)) continue;
      f.alive = false;
      for (int e = 0; e < 3; ++e) {
        const std::pair<int, int> edge{f.v[e], f.v[(e + 1) % 3]};
        const auto twin = std::find(rim_.begin(), rim_.end(), std::pair<int, int>{edge.second, edge.first});
        if (twin != rim_.end()) rim_.erase(twin);
        else rim_.push_back(edge);
      }
    }
    if (rim_.empty()) return false;
    for (const auto& [i, j] : rim_) add(i, j, iw);
    return true;
  }

  std::size_t size() const { return faces_.size(); }

 private:
  std::vector<EpaVertex>& verts_;
  std::vector<Face>& faces_;
  std::vector<std::pair<int, int>>& rim_;
  Vec3 inside_;
};

}  // namespace

EpaResult epa(const PlacedShape& A, const PlacedShape& B, const Simplex& start) {
  EpaResult r;
  thread_local std::vector<EpaVertex> verts;
  verts.clear();
  for (int i = 0; i < start.n; ++i) verts.push_back({start.w[i], start.a[i], start.b[i]});
  Hints hints;
  if (verts.size() < 4 && !encloseOrigin(verts, A, B, hints)) {
    r.ok = true;  // A - B is flat around the origin: touching, no depth
    r.depth = 0;
    r.pa = r.pb = verts[0].a;
    return r;
  }
  thread_local std::vector<Face> faces;
  thread_local std::vector<std::pair<int, int>> rim;
  Polytope poly(verts, faces, rim);
  int best = -1;
  for (int iter = 0; iter < 128; ++iter) {
    best = poly.nearest();
    if (best < 0 || !std::isfinite(faces[best].dist)) return r;
    const Face face = faces[best];
    const EpaVertex w = minkowski(A, B, face.n, hints);
    const double reach = w.w.dot(face.n);
    if (reach - face.dist <= kEpaTolerance) break;  // the face is within tolerance of A - B's boundary
    if (!poly.expand(w)) break;
    if (poly.size() > 2000) break;
  }
  if (best < 0) return r;
  const Face& f = faces[best];
  // The origin's projection on the face, by barycentric weights.
  const Vec3 p = f.n * f.dist;
  const Vec3 &a = verts[f.v[0]].w, &b = verts[f.v[1]].w, &c = verts[f.v[2]].w;
  const Vec3 v0 = b - a, v1 = c - a, v2 = p - a;
  const double d00 = v0.dot(v0), d01 = v0.dot(v1), d11 = v1.dot(v1), d20 = v2.dot(v0), d21 = v2.dot(v1);
  const double den = d00 * d11 - d01 * d01;
  double lb = 1.0 / 3, lc = 1.0 / 3;
  if (den > 0) {
    lb = (d11 * d20 - d01 * d21) / den;
    lc = (d00 * d21 - d01 * d20) / den;
  }
  const double la = 1 - lb - lc;
  r.ok = true;
  r.depth = std::max(0.0, f.dist);
  r.normal = f.n;
  r.pa = la * verts[f.v[0]].a + lb * verts[f.v[1]].a + lc * verts[f.v[2]].a;
  r.pb = la * verts[f.v[0]].b + lb * verts[f.v[1]].b + lc * verts[f.v[2]].b;
  return r;
}

}  // namespace egotwin::twin::geometry
