// FCL 0.7 as the independent reference for self-collision, shared by the
// tests and the benchmark: links' collision meshes as FCL triangle models
// (BVH, OBBRSS), SelfCollision's convex pieces as FCL shapes (fcl::Convex
// for hulls), random DG-5F hand poses (uniform in the limits, or glove
// values through the manus_dg5f_egopi hand map), and the comparison of
// SelfCollision's contacts and distances with FCL's on the meshes.
// Header-only; link the executable with FCL (`fcl`).
#pragma once

#include <fcl/geometry/bvh/BVH_model.h>
#include <fcl/geometry/shape/box.h>
#include <fcl/geometry/shape/capsule.h>
#include <fcl/geometry/shape/convex.h>
#include <fcl/geometry/shape/cylinder.h>
#include <fcl/geometry/shape/sphere.h>
#include <fcl/math/bv/OBBRSS.h>
#include <fcl/narrowphase/collision.h>
#include <fcl/narrowphase/distance.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <limits>
#include <memory>
#include <random>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "retarget/hand_map.h"
#include "retarget/manus.h"
#include "tests/support/test_support.h"
#include "twin/self_collision.h"

namespace egotwin::test {

using FclGeometry = std::shared_ptr<fcl::CollisionGeometryd>;
using FclMesh = std::shared_ptr<fcl::BVHModel<fcl::OBBRSSd>>;

inline fcl::Transform3d fclTransform(const Eigen::Isometry3d& X) {
  fcl::Transform3d T = fcl::Transform3d::Identity();
  T.linear() = X.linear();
  T.translation() = X.translation();
  return T;
}

// A link's collision meshes, all in one FCL triangle model in the link
// frame; null for a link without mesh geometry.
inline FclMesh fclLinkMesh(const twin::RobotModel& m, int link) {
  std::vector<fcl::Vector3d> points;
  std::vector<fcl::Triangle> triangles;
  for (const auto& g : m.link_collisions[link]) {
    if (g.kind != twin::GeometryKind::kMesh || !g.mesh) continue;
    for (const auto& part : g.mesh->parts) {
      const auto base = points.size();
      for (const auto& v : part.vertices) points.push_back(g.X_LG * v.cast<double>());
      for (std::size_t k = 0; k + 2 < part.indices.size(); k += 3)
        triangles.emplace_back(base + part.indices[k], base + part.indices[k + 1], base + part.indices[k + 2]);
    }
  }
  if (triangles.empty()) return nullptr;
  auto model = std::make_shared<fcl::BVHModel<fcl::OBBRSSd>>();
  model->beginModel(static_cast<int>(triangles.size()), static_cast<int>(points.size()));
  model->addSubModel(points, triangles);
  model->endModel();
  return model;
}

// One of SelfCollision's pieces as the FCL shape of the same geometry, in
// the piece frame (CollisionPiece::X_LG places it in the link).
inline FclGeometry fclPiece(const twin::CollisionPiece& p) {
  using Shape = twin::CollisionPiece::Shape;
  switch (p.shape) {
    case Shape::kSphere: return std::make_shared<fcl::Sphered>(p.radius);
    case Shape::kCapsule: return std::make_shared<fcl::Capsuled>(p.radius, 2 * p.half_length);
    case Shape::kBox: return std::make_shared<fcl::Boxd>(2 * p.half_extents);
    case Shape::kCylinder: return std::make_shared<fcl::Cylinderd>(p.radius, 2 * p.half_length);
    case Shape::kConvex: {
      auto vertices = std::make_shared<std::vector<fcl::Vector3d>>(p.vertices.begin(), p.vertices.end());
      auto faces = std::make_shared<std::vector<int>>();
      for (const auto& t : p.triangles) faces->insert(faces->end(), {3, t[0], t[1], t[2]});
      return std::make_shared<fcl::Convexd>(vertices, static_cast<int>(p.triangles.size()), faces);
    }
  }
  return nullptr;
}

struct FclPieces {
  // Per link, per piece: the shape, its core (spheres and capsules with
  // radius 0: a point, a segment; the shape itself otherwise), the radius
  // the core is swept by, and the piece's pose in the link.
  std::vector<std::vector<FclGeometry>> shapes, cores;
  std::vector<std::vector<double>> radius;
  std::vector<std::vector<Eigen::Isometry3d>> X_LG;
};

inline FclPieces fclPieces(const twin::SelfCollision& sc) {
  using Shape = twin::CollisionPiece::Shape;
  FclPieces out;
  const int n = static_cast<int>(sc.model().link_name.size());
  out.shapes.resize(n);
  out.cores.resize(n);
  out.radius.resize(n);
  out.X_LG.resize(n);
  for (int l = 0; l < n; ++l)
    for (const auto& p : sc.pieces(l)) {
      out.shapes[l].push_back(fclPiece(p));
      const bool round = p.shape == Shape::kSphere || p.shape == Shape::kCapsule;
      twin::CollisionPiece core = p;
      core.radius = 0;
      out.cores[l].push_back(round ? fclPiece(core) : out.shapes[l].back());
      out.radius[l].push_back(round ? p.radius : 0.0);
      out.X_LG[l].push_back(p.X_LG);
    }
  return out;
}

// FCL's signed distance (m) between two links' pieces: the least over
// piece pairs. Polytopes (fcl::Convex hulls, boxes): libccd's GJK, and its
// EPA where they overlap. Spheres and capsules: FCL's distance between
// their cores (a point, a segment: closed forms, or GJK on polytopes) less
// the radii; where the cores themselves meet, FCL's collide() depth where
// that is exact (sphere-sphere, sphere-capsule, sphere-box). NaN for an
// overlap FCL has no exact depth for (MPR's estimate only; its EPA asserts
// on curved shapes, and its GJK distance on them is off by up to ~10 um
// near contact).
inline double fclPieceDistance(const FclPieces& f, const twin::KinematicsData& data, int a, int b) {
  fcl::DistanceRequestd signed_request;
  signed_request.enable_signed_distance = true;
  signed_request.gjk_solver_type = fcl::GST_LIBCCD;
  signed_request.distance_tolerance = 1e-9;
  fcl::DistanceRequestd plain_request;
  plain_request.distance_tolerance = 1e-9;
  fcl::CollisionRequestd contact_request;
  contact_request.enable_contact = true;
  auto polytope = [](fcl::NODE_TYPE t) { return t == fcl::GEOM_CONVEX || t == fcl::GEOM_BOX; };
  auto exactDepth = [](fcl::NODE_TYPE x, fcl::NODE_TYPE y) {
    if (x > y) std::swap(x, y);
    return (x == fcl::GEOM_SPHERE && (y == fcl::GEOM_SPHERE || y == fcl::GEOM_CAPSULE)) ||
           (x == fcl::GEOM_BOX && y == fcl::GEOM_SPHERE);
  };
  double best = std::numeric_limits<double>::infinity();
  for (std::size_t i = 0; i < f.shapes[a].size(); ++i)
    for (std::size_t j = 0; j < f.shapes[b].size(); ++j) {
      const fcl::CollisionGeometryd *ga = f.shapes[a][i].get(), *gb = f.shapes[b][j].get();
      const fcl::Transform3d ta = fclTransform(data.X_WL[a] * f.X_LG[a][i]);
      const fcl::Transform3d tb = fclTransform(data.X_WL[b] * f.X_LG[b][j]);
      fcl::DistanceResultd result;
      if (polytope(ga->getNodeType()) && polytope(gb->getNodeType())) {
        fcl::distance(ga, ta, gb, tb, signed_request, result);
        best = std::min(best, result.min_distance);
        continue;
      }
      const double radii = f.radius[a][i] + f.radius[b][j];
      fcl::distance(f.cores[a][i].get(), ta, f.cores[b][j].get(), tb, plain_request, result);
      if (result.min_distance > 0) {
        best = std::min(best, result.min_distance - radii);
        continue;
      }
      if (!exactDepth(ga->getNodeType(), gb->getNodeType())) return std::numeric_limits<double>::quiet_NaN();
      fcl::CollisionResultd contact;
      fcl::collide(ga, ta, gb, tb, contact_request, contact);
      best = std::min(best, contact.isCollision() ? -contact.getContact(0).penetration_depth : 0.0);
    }
  return best;
}

// Random plausible glove samples (flexions 0..90 deg, spreads +-20 deg)
// through the Ego-Pi Manus map onto one DG-5F.
class GlovePoses {
 public:
  GlovePoses(std::shared_ptr<const twin::RobotModel> model, twin::HandSide side)
      : map_(retarget::loadHandMap(assetsDir() + "/maps/manus_dg5f_egopi.yaml"), std::move(model), side),
        targets_(map_.initialTargets()) {}

  static retarget::GloveValues randomGlove(std::mt19937& rng) {
    retarget::GloveValues g;
    std::uniform_real_distribution<double> flex(0, 90), spread(-20, 20);
    for (int i = 0; i < retarget::kGloveValues; ++i) g[i] = i % 4 == 0 ? spread(rng) : flex(rng);
    return g;
  }
  // Writes the mapped hand joints of `g` into q (mimic followers applied).
  void apply(const retarget::GloveValues& g, Eigen::VectorXd& q) {
    map_.map(g.data(), retarget::kGloveValues, targets_);
    map_.apply(targets_, q);
  }

 private:
  retarget::HandMap map_;
  retarget::HandTargets targets_;
};

// Half uniform in the limits, half mapped glove samples: `count` hand
// configurations of a bare DG-5F model (its hand side from its joint names).
inline std::vector<Eigen::VectorXd> dg5fConfigurations(std::shared_ptr<const twin::RobotModel> model, int count,
                                                       unsigned seed) {
  const twin::HandSide side = model->findJoint("rj_dg_1_1") >= 0 ? twin::HandSide::kRight : twin::HandSide::kLeft;
  GlovePoses glove(model, side);
  std::mt19937 rng(seed);
  std::vector<Eigen::VectorXd> out;
  for (int k = 0; k < count; ++k) {
    if (k % 2 == 0) {
      out.push_back(randomConfiguration(*model, rng));
    } else {
      Eigen::VectorXd q = model->neutralConfiguration();
      glove.apply(GlovePoses::randomGlove(rng), q);
      out.push_back(q);
    }
  }
  return out;
}

// The generalized winding number of a point (link frame) with respect to a
// link's collision meshes: 1 inside a closed mesh, 0 outside.
inline double windingNumber(const twin::RobotModel& m, int link, const Eigen::Vector3d& p_L) {
  double w = 0;
  for (const auto& g : m.link_collisions[link]) {
    if (g.kind != twin::GeometryKind::kMesh || !g.mesh) continue;
    for (const auto& part : g.mesh->parts)
      for (std::size_t k = 0; k + 2 < part.indices.size(); k += 3) {
        const Eigen::Vector3d a = g.X_LG * part.vertices[part.indices[k]].cast<double>() - p_L;
        const Eigen::Vector3d b = g.X_LG * part.vertices[part.indices[k + 1]].cast<double>() - p_L;
        const Eigen::Vector3d c = g.X_LG * part.vertices[part.indices[k + 2]].cast<double>() - p_L;
        const double la = a.norm(), lb = b.norm(), lc = c.norm();
        w += 2 * std::atan2(a.dot(b.cross(c)), la * lb * lc + a.dot(b) * lc + b.dot(c) * la + c.dot(a) * lb);
      }
  }
  return w / (4 * M_PI);
}

// Whether one link's meshes lie inside the other's (no surfaces cross, so
// FCL finds them apart): a vertex of each tested by winding number.
inline bool containedEitherWay(const twin::RobotModel& m, const twin::KinematicsData& data, int a, int b) {
  for (const auto& [inner, outer] : {std::pair{a, b}, std::pair{b, a}})
    for (const auto& g : m.link_collisions[inner]) {
      if (g.kind != twin::GeometryKind::kMesh || !g.mesh || g.mesh->parts.empty() || g.mesh->parts[0].vertices.empty())
        continue;
      const Eigen::Vector3d p = data.X_WL[outer].inverse() * data.X_WL[inner] * g.X_LG *
                                g.mesh->parts[0].vertices[0].cast<double>();
      if (windingNumber(m, outer, p) > 0.5) return true;
      break;
    }
  return false;
}

// SelfCollision against FCL on the exact meshes, over configurations.
struct FclComparison {
  long configurations = 0, pair_checks = 0;
  long fcl_contacts = 0, our_contacts = 0, both_contacts = 0;
  long contained = 0;               // pairs in contact for ours, one mesh inside the other (FCL: apart)
  long separated_near = 0;          // pairs FCL finds apart by less than `near` (not contained)
  double max_separated_error = 0;   // m, |ours - FCL| over those
  std::vector<double> separated_errors;  // m
  double fcl_seconds = 0, our_seconds = 0;  // contact queries on every pair, all configurations
  std::string worst_false_contact, worst_missed_contact, worst_separated;
  double worst_false_gap = -1, worst_missed_depth = 1;

  double precision() const { return our_contacts ? double(both_contacts) / our_contacts : 1.0; }
  double recall() const { return fcl_contacts ? double(both_contacts) / fcl_contacts : 1.0; }
};

// Per configuration and checked pair: contact by FCL's collide() on the
// meshes against ours (signed distance < 0); for pairs FCL finds apart and
// ours within `near` (m), FCL's mesh distance against ours, except where
// ours is in contact because one mesh lies wholly inside the other (a
// winding-number test; FCL sees no surfaces cross there and counts it apart). Timed first,
// each on one core: FCL's collide() over every pair, and ours (closePairs
// at margin 0, no cache). The distance comparison then runs on `threads`.
inline FclComparison compareWithFcl(const twin::SelfCollision& sc, const std::vector<Eigen::VectorXd>& qs,
                                    double near = 0.02, int threads = 1) {
  using Clock = std::chrono::steady_clock;
  const twin::RobotModel& m = sc.model();
  std::vector<FclMesh> mesh(m.link_name.size());
  for (std::size_t l = 0; l < mesh.size(); ++l) mesh[l] = fclLinkMesh(m, static_cast<int>(l));
  const auto& pairs = sc.pairs();
  FclComparison c;
  c.configurations = static_cast<long>(qs.size());
  c.pair_checks = static_cast<long>(qs.size() * pairs.size());
  const fcl::CollisionRequestd collide_request;
  std::vector<char> fcl_contact(qs.size() * pairs.size(), 0);
  std::vector<std::vector<std::pair<int, int>>> our_contacts(qs.size());
  {
    twin::KinematicsData data(m);
    std::vector<twin::LinkPairDistance> contacts;
    std::vector<fcl::Transform3d> T(m.link_name.size());
    for (std::size_t k = 0; k < qs.size(); ++k) {
      twin::forwardKinematics(m, qs[k], data);
      for (std::size_t l = 0; l < T.size(); ++l) T[l] = fclTransform(data.X_WL[l]);
      auto start = Clock::now();
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const auto [a, b] = pairs[i];
        if (!mesh[a] || !mesh[b]) continue;
        fcl::CollisionResultd result;
        fcl::collide(mesh[a].get(), T[a], mesh[b].get(), T[b], collide_request, result);
        fcl_contact[k * pairs.size() + i] = result.isCollision();
      }
      c.fcl_seconds += std::chrono::duration<double>(Clock::now() - start).count();
      start = Clock::now();
      sc.closePairs(data, pairs, 0.0, contacts);
      c.our_seconds += std::chrono::duration<double>(Clock::now() - start).count();
      for (const auto& d : contacts) our_contacts[k].emplace_back(d.link_a, d.link_b);
    }
  }
  // Distances, configurations split among the threads; merged in order.
  std::vector<FclComparison> part(std::max(1, threads));
  auto work = [&](int t) {
    FclComparison& r = part[t];
    twin::KinematicsData data(m);
    std::vector<twin::LinkPairDistance> close;
    std::vector<fcl::Transform3d> T(m.link_name.size());
    const fcl::DistanceRequestd distance_request;
    auto name = [&](int a, int b, const Eigen::VectorXd& q) {
      std::ostringstream s;
      s << m.link_name[a] << " / " << m.link_name[b] << " at q = [" << q.transpose() << "]";
      return s.str();
    };
    for (std::size_t k = t; k < qs.size(); k += part.size()) {
      const Eigen::VectorXd& q = qs[k];
      twin::forwardKinematics(m, q, data);
      for (std::size_t l = 0; l < T.size(); ++l) T[l] = fclTransform(data.X_WL[l]);
      sc.closePairs(data, pairs, near, close);
      std::size_t n = 0, j = 0;  // close and our_contacts[k] are in pairs() order
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const auto [a, b] = pairs[i];
        double ours = std::numeric_limits<double>::infinity();
        if (n < close.size() && close[n].link_a == a && close[n].link_b == b) ours = close[n++].distance;
        bool our_contact = false;
        if (j < our_contacts[k].size() && our_contacts[k][j] == std::pair<int, int>(a, b)) our_contact = true, ++j;
        const bool theirs = fcl_contact[k * pairs.size() + i];
        r.fcl_contacts += theirs;
        r.our_contacts += our_contact;
        r.both_contacts += theirs && our_contact;
        if (theirs && !our_contact && ours < r.worst_missed_depth) {
          r.worst_missed_depth = ours;
          r.worst_missed_contact = name(a, b, q) + " (ours " + std::to_string(ours * 1e3) + " mm)";
        }
        if (theirs || !std::isfinite(ours) || !mesh[a] || !mesh[b]) continue;
        if (our_contact && containedEitherWay(m, data, a, b)) {
          ++r.contained;  // a collision FCL's surface test cannot see: not a separated pair
          continue;
        }
        fcl::DistanceResultd result;
        fcl::distance(mesh[a].get(), T[a], mesh[b].get(), T[b], distance_request, result);
        const double d = result.min_distance;
        if (our_contact && d > r.worst_false_gap) {
          r.worst_false_gap = d;
          r.worst_false_contact = name(a, b, q) + " (FCL " + std::to_string(d * 1e3) + " mm apart, ours " +
                                  std::to_string(ours * 1e3) + " mm)";
        }
        if (d >= near) continue;
        ++r.separated_near;
        const double error = std::abs(ours - d);
        r.separated_errors.push_back(error);
        if (error > r.max_separated_error) {
          r.max_separated_error = error;
          r.worst_separated = name(a, b, q) + " (FCL " + std::to_string(d * 1e3) + " mm, ours " +
                              std::to_string(ours * 1e3) + " mm)";
        }
      }
    }
  };
  std::vector<std::thread> pool;
  for (int t = 1; t < static_cast<int>(part.size()); ++t) pool.emplace_back(work, t);
  work(0);
  for (auto& t : pool) t.join();
  for (const FclComparison& r : part) {
    c.fcl_contacts += r.fcl_contacts;
    c.our_contacts += r.our_contacts;
    c.both_contacts += r.both_contacts;
    c.separated_near += r.separated_near;
    c.contained += r.contained;
    c.separated_errors.insert(c.separated_errors.end(), r.separated_errors.begin(), r.separated_errors.end());
    if (r.max_separated_error > c.max_separated_error)
      c.max_separated_error = r.max_separated_error, c.worst_separated = r.worst_separated;
    if (r.worst_false_gap > c.worst_false_gap) c.worst_false_gap = r.worst_false_gap, c.worst_false_contact = r.worst_false_contact;
    if (r.worst_missed_depth < c.worst_missed_depth)
      c.worst_missed_depth = r.worst_missed_depth, c.worst_missed_contact = r.worst_missed_contact;
  }
  return c;
}

}  // namespace egotwin::test
