#include "twin/geometry/shape_distance.h"

#include <Eigen/Geometry>

#include <algorithm>

#include "twin/geometry/closest_on_segments.h"
#include "twin/geometry/epa.h"
#include "twin/geometry/gjk.h"

namespace egotwin::twin::geometry {
namespace {

using Vec3 = Eigen::Vector3d;

// Sphere and capsule cores are segments: closed form.
ShapeDistance roundDistance(const PlacedShape& A, const PlacedShape& B) {
  ShapeDistance r;
  const double ra = A.margin, rb = B.margin;
  const Vec3 za = A.R.col(2) * (A.shape->kind == ShapeKind::kCapsule ? A.shape->half_length : 0);
  const Vec3 zb = B.R.col(2) * (B.shape->kind == ShapeKind::kCapsule ? B.shape->half_length : 0);
  Vec3 ca, cb;
  closestOnSegments(A.t - za, A.t + za, B.t - zb, B.t + zb, ca, cb);
  Vec3 dir = cb - ca;
  const double len = dir.norm();
  if (len > 0) {
    dir /= len;
  } else {  // crossing cores: any direction across both
    dir = za.cross(zb);
    if (dir.squaredNorm() == 0) dir = za.cross(Vec3::UnitX());
    if (dir.squaredNorm() == 0) dir = za.cross(Vec3::UnitY());
    if (dir.squaredNorm() == 0) dir = Vec3::UnitZ();
    dir.normalize();
  }
  r.exact = true;
  r.distance = r.lower = len - ra - rb;
  r.pa = ca + dir * ra;
  r.pb = cb - dir * rb;
  return r;
}

}  // namespace

ShapeDistance shapeDistance(const PlacedShape& A, const PlacedShape& B, double threshold, double cap,
                            const Eigen::Vector3d* probe) {
  if (isRound(A.shape->kind) && isRound(B.shape->kind)) return roundDistance(A, B);
  ShapeDistance r;
  const double ra = A.margin, rb = B.margin;
  // Along any unit u, A - B reaches h_A(u) + h_B(-u): the signed distance
  // is at least minus that (the depth at most that).
  if (probe && cap < 0) {
    const double reach = (fullSupport(A, *probe) - fullSupport(B, -*probe)).dot(*probe);
    if (-reach > std::min(cap, threshold)) {
      r.lower = -reach;
      return r;
    }
  }
  const GjkResult g = gjk(A, B, threshold + ra + rb);
  if (g.beyond) {
    r.lower = g.lower - ra - rb;
    return r;
  }
  if (!g.overlap) {
    Vec3 dir = g.pb - g.pa;
    const double len = dir.norm();
    if (len > 0) dir /= len;
    r.exact = true;
    r.distance = r.lower = g.distance - ra - rb;
    r.pa = g.pa + dir * ra;
    r.pb = g.pb - dir * rb;
    return r;
  }
  // The cores overlap. A quick bound on the depth first: along any unit
  // u it is at most h_A(u) + h_B(-u) less the overlap.
  if (cap < 0) {
    Vec3 u = B.centre - A.centre;
    if (u.squaredNorm() > 0) {
      u.normalize();
      const double reach = (fullSupport(A, u) - fullSupport(B, -u)).dot(u);
      if (-reach > cap) {
        r.lower = -reach;
        return r;
      }
    }
  }
  const EpaResult e = epa(A, B, g.simplex);
  if (!e.ok) {  // no depth found: report touching, the conservative answer
    r.exact = true;
    r.distance = r.lower = 0;
    r.pa = r.pb = (A.centre + B.centre) / 2;
    return r;
  }
  // The cores overlap by e.depth; balls swept round them add their radii
  // (the boundary of M + ball(r) is M's own pushed out by r).
  r.exact = true;
  r.distance = r.lower = -(e.depth + ra + rb);
  r.normal = e.normal;
  r.pa = e.pa + e.normal * ra;
  r.pb = e.pb - e.normal * rb;
  return r;
}

}  // namespace egotwin::twin::geometry
