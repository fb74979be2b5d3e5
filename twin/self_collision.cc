#include "twin/self_collision.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "twin/collision_geometry.h"
#include "twin/geometry/mesh_pair.h"
#include "twin/geometry/shape_distance.h"

namespace egotwin::twin {

namespace {

using Vec3 = Eigen::Vector3d;
using Mat3 = Eigen::Matrix3d;
constexpr double kInf = std::numeric_limits<double>::infinity();

// With a cache, GJK runs on past the margin until it proves this much
// more (m): a better bound lets the pair sleep longer. Results are the same.
constexpr double kCacheSlack = 0.002;

// m: a pair whose pieces' nearest points lie farther than this from their
// meshes (together), or whose overlapping pieces may stand off their
// meshes by more, is settled on the meshes' triangles.
constexpr double kExactTolerance = 1e-4;
// m: a point this close to a mesh counts as on it.
constexpr double kFlush = 1e-5;
// m: the meshes' distance is found to within this (node and triangle pairs
// no closer than the best so far less this are passed over).
constexpr double kMeshTolerance = 1e-6;

// A piece at its world pose, with its box's centre.
struct Posed {
  geometry::PlacedShape placed;
  const Piece* piece = nullptr;
  Vec3 box;  // its box's centre, world
};

Posed pose(const Piece& p, const Eigen::Isometry3d& X_WL) {
  Posed s;
  s.piece = &p;
  s.placed.shape = &p.shape;
  s.placed.R = X_WL.linear() * p.X_LG.linear();
  s.placed.t = X_WL * p.X_LG.translation();
  s.placed.centre = X_WL * p.centre_L;
  s.placed.margin = p.shape.margin();
  s.box = s.placed.R * p.box_centre + s.placed.t;
  return s;
}

// A lower bound on the distance of two boxes (rotation, centre, half
// extents; m): the widest gap between them along either box's axes
// (negative when they overlap).
double boxGap(const Mat3& Ra, const Vec3& ca, const Vec3& ha, const Mat3& Rb, const Vec3& cb, const Vec3& hb) {
  const Mat3 R = Ra.transpose() * Rb;
  const Vec3 t = Ra.transpose() * (cb - ca);
  const Mat3 absR = R.cwiseAbs();
  double gap = -kInf;
  for (int i = 0; i < 3; ++i) gap = std::max(gap, std::abs(t[i]) - ha[i] - absR.row(i).dot(hb));
  for (int j = 0; j < 3; ++j) gap = std::max(gap, std::abs(R.col(j).dot(t)) - absR.col(j).dot(ha) - hb[j]);
  return gap;
}

double boxGap(const Posed& A, const Posed& B) {
  return boxGap(A.placed.R, A.box, A.piece->box_half, B.placed.R, B.box, B.piece->box_half);
}

// A link as its pieces' bounds see it: its pose, sphere (world) and box (link frame).
struct LinkBound {
  const Eigen::Isometry3d* X_WL = nullptr;
  Vec3 centre;
  double radius = 0;
  Vec3 box_centre, box_half;
};

// A lower bound on the distance from a ball (world) to a link's box.
double ballToBoxGap(const Vec3& c, double r, const LinkBound& l) {
  const Vec3 local = l.X_WL->linear().transpose() * (c - l.X_WL->translation());
  return ((local - l.box_centre).cwiseAbs() - l.box_half).cwiseMax(0.0).norm() - r;
}

// A lower bound on two pieces' distance: their bounding spheres' gap, and
// where that is within `cutoff` and a piece is not round (round pairs go
// straight to their closed form), the better of it and their boxes' gap.
double pieceGap(const Posed& A, const Posed& B, double cutoff) {
  const double spheres = (A.placed.centre - B.placed.centre).norm() - A.piece->bound - B.piece->bound;
  if (spheres > cutoff || (geometry::isRound(A.piece->shape.kind) && geometry::isRound(B.piece->shape.kind)))
    return spheres;
  return std::max(spheres, boxGap(A, B));
}

// Per-thread scratch for a pair's piece poses and candidate piece pairs.
struct Scratch {
  std::vector<std::pair<double, std::pair<int, int>>> candidates;
  std::vector<int> near_a, near_b;
  // Each link's pieces posed once per query (stamp: the query they are for).
  std::vector<std::vector<Posed>> posed;
  std::vector<unsigned> stamp;
  unsigned query = 0;

  void begin(std::size_t links) {
    if (posed.size() < links) posed.resize(links), stamp.resize(links, 0);
    if (++query == 0) std::fill(stamp.begin(), stamp.end(), 0), query = 1;
  }
  const std::vector<Posed>& pieces(int link, const std::vector<Piece>& ps, const Eigen::Isometry3d& X_WL) {
    if (stamp[link] != query) {
      stamp[link] = query;
      posed[link].resize(ps.size());
      for (std::size_t i = 0; i < ps.size(); ++i) posed[link][i] = pose(ps[i], X_WL);
    }
    return posed[link];
  }
};

Scratch& scratch() {
  thread_local Scratch s;
  return s;
}

}  // namespace

struct SelfCollision::Impl : CollisionGeometry {
  explicit Impl(CollisionGeometry&& g) : CollisionGeometry(std::move(g)) {}
};

SelfCollision::SelfCollision(std::shared_ptr<const RobotModel> model, const SelfCollisionOptions& options)
    : model_(std::move(model)), impl_(std::make_unique<Impl>(buildCollisionGeometry(*model_, options))) {
  const RobotModel& m = *model_;
  const int nlinks = static_cast<int>(m.link_name.size());
  // Every two links with pieces, less those of one rigid body or of two
  // bodies joined by one movable joint.
  const std::vector<int> bodies = m.rigidBodies();
  for (int a = 0; a < nlinks; ++a)
    for (int b = a + 1; b < nlinks; ++b) {
      if (impl_->pieces[a].empty() || impl_->pieces[b].empty() || m.adjacentBodies(bodies, a, b)) continue;
      pairs_.emplace_back(a, b);
    }
}

SelfCollision::~SelfCollision() = default;

namespace {

LinkBound linkBoundOf(const CollisionGeometry& g, const KinematicsData& data, int link) {
  LinkBound b;
  b.X_WL = &data.X_WL[link];
  b.centre = data.X_WL[link] * g.centre_L[link];
  b.radius = g.radius[link];
  b.box_centre = g.box_centre_L[link];
  b.box_half = g.box_half_L[link];
  return b;
}

}  // namespace

bool SelfCollision::checks(int link_a, int link_b) const {
  const auto key = std::minmax(link_a, link_b);
  return std::binary_search(pairs_.begin(), pairs_.end(), std::pair<int, int>(key.first, key.second));
}

const std::vector<CollisionPiece>& SelfCollision::pieces(int link) const { return impl_->public_pieces.at(link); }

const SelfCollisionBuildStats& SelfCollision::buildStats() const { return impl_->stats; }

namespace {

// Signed distance of two links' pieces, when below `cutoff` (m): piece
// pairs in order of their bounding spheres' gap, each skipped once that
// gap exceeds the best distance so far or the cutoff. `lower` gets a lower
// bound on the distance (the distance itself where it was measured);
// `slack` (m) lets GJK run on past the cutoff for a better bound.
bool linkDistance(const std::vector<Posed>& pa, const std::vector<Posed>& pb, const LinkBound& la,
                  const LinkBound& lb, double cutoff, double slack, LinkPairDistance& out, double& lower, int& wa,
                  int& wb) {
  Scratch& s = scratch();
  double best = kInf;
  lower = kInf;
  wa = wb = 0;
  if (pa.size() == 1 && pb.size() == 1) {
    const double gap = pieceGap(pa[0], pb[0], cutoff);
    if (gap > cutoff) {
      lower = gap;
      return false;
    }
    const geometry::ShapeDistance r = geometry::shapeDistance(pa[0].placed, pb[0].placed, cutoff + slack, kInf);
    lower = r.lower;
    if (!r.exact || r.distance >= cutoff) return false;
    out.distance = r.distance;
    out.p_a = r.pa;
    out.p_b = r.pb;
    return true;
  }
  // Pieces against the other link's sphere and box first, then the pairs of those left.
  s.candidates.clear();
  s.near_a.clear();
  s.near_b.clear();
  auto nearOther = [&](const std::vector<Posed>& ps, const LinkBound& other, std::vector<int>& near) {
    for (std::size_t i = 0; i < ps.size(); ++i) {
      const Vec3& c = ps[i].placed.centre;
      const double r = ps[i].piece->bound;
      double gap = (c - other.centre).norm() - r - other.radius;
      if (gap <= cutoff) gap = std::max(gap, ballToBoxGap(c, r, other));
      if (gap > cutoff) lower = std::min(lower, gap);
      else near.push_back(static_cast<int>(i));
    }
  };
  nearOther(pa, lb, s.near_a);
  nearOther(pb, la, s.near_b);
  for (int i : s.near_a)
    for (int j : s.near_b) {
      const double gap = pieceGap(pa[i], pb[j], cutoff);
      if (gap > cutoff) {
        lower = std::min(lower, gap);
        continue;
      }
      s.candidates.push_back({gap, {i, j}});
    }
  std::sort(s.candidates.begin(), s.candidates.end());
  bool found = false;
  Vec3 normal;  // the deepest overlap's so far: the next pairs' depths are first bounded along it
  bool have_normal = false;
  for (const auto& [gap, ij] : s.candidates) {
    if (gap > std::min(cutoff, best)) {  // and so are all after it
      lower = std::min(lower, gap);
      break;
    }
    const geometry::ShapeDistance r =
        geometry::shapeDistance(pa[ij.first].placed, pb[ij.second].placed, std::min(cutoff + slack, best), best,
                                have_normal ? &normal : nullptr);
    lower = std::min(lower, r.lower);
    if (r.exact && r.distance < best) {
      best = r.distance;
      if (best < 0 && r.normal.squaredNorm() > 0) normal = r.normal, have_normal = true;
      if (best < cutoff) {
        found = true;
        out.distance = r.distance;
        out.p_a = r.pa;
        out.p_b = r.pb;
        wa = ij.first;
        wb = ij.second;
      }
    }
  }
  lower = std::min(lower, best);
  return found;
}

// A bound on how far any point within `radius` of `centre_L` moved from
// pose X0 to X1: the centre's travel plus the chord the turn sweeps at
// that radius (2 sin(angle / 2) = sqrt(3 - trace(R1 R0^T))).
double motionBound(const Eigen::Isometry3d& X0, const Eigen::Isometry3d& X1, const Eigen::Vector3d& centre_L,
                   double radius) {
  const double travel = (X1 * centre_L - X0 * centre_L).norm();
  const double trace = X1.linear().cwiseProduct(X0.linear()).sum();
  return travel + radius * std::sqrt(std::max(0.0, 3 - trace));
}

// The decomposition's figure for how far a piece stands off its link's
// mesh at a witness point (world): 0 for primitives, which are the geometry.
double sampledStandOff(const Piece& p, const Eigen::Isometry3d& X_WL, const Vec3& witness) {
  if (p.shape.kind != geometry::ShapeKind::kConvex || !p.hull->measured) return 0;
  return deviationAt(*p.hull, (X_WL * p.X_LG).inverse() * witness);
}

}  // namespace

// A pair the pieces put within `cutoff`: where they may stand off the
// meshes by more than kExactTolerance there, the meshes' triangles decide
// (pieces hold the solids, so the meshes are never closer than the pieces).
bool SelfCollision::settle(const KinematicsData& data, int a, int b, double cutoff, int wa, int wb,
                           LinkPairDistance& d) const {
  const Impl& im = *impl_;
  if (!im.exact[a] || !im.exact[b]) return true;
  const Piece &pa = im.pieces[a][wa], &pb = im.pieces[b][wb];
  const Eigen::Isometry3d X_AW = data.X_WL[a].inverse(), X_BW = data.X_WL[b].inverse();
  if (d.distance >= 0) {
    // The meshes are at least as far apart as the pieces, and at most as
    // far as the pieces' nearest points plus those points' distances to
    // their meshes: within kExactTolerance, the pieces' answer stands (the
    // decomposition's sampled figures first, the meshes themselves then).
    if (sampledStandOff(pa, data.X_WL[a], d.p_a) + sampledStandOff(pb, data.X_WL[b], d.p_b) <= kExactTolerance &&
        im.exact[a]->distanceTo(X_AW * d.p_a) + im.exact[b]->distanceTo(X_BW * d.p_b) <= kExactTolerance)
      return true;
  } else {
    // Overlapping pieces that follow their meshes: the solids overlap.
    const double loose = (pa.hull ? pa.hull->deviation : 0) + (pb.hull ? pb.hull->deviation : 0);
    if (loose <= kExactTolerance) return true;
  }
  const Eigen::Isometry3d X_AB = data.X_WL[a].inverse() * data.X_WL[b];
  if (d.distance < 0) {
    // In contact where a witness point on one mesh (its face flush with
    // it) lies inside the other, where the meshes cross, or where one
    // lies inside the other (then no surfaces cross); the pieces' depth stands.
    auto onMesh = [&](const Piece& p, int link, const Eigen::Isometry3d& X_LW, const Vec3& w) {
      return sampledStandOff(p, data.X_WL[link], w) <= kFlush && im.exact[link]->distanceTo(X_LW * w) <= kFlush;
    };
    if (onMesh(pa, a, X_AW, d.p_a) && im.exact[b]->inside(X_BW * d.p_a)) return true;
    if (onMesh(pb, b, X_BW, d.p_b) && im.exact[a]->inside(X_AW * d.p_b)) return true;
    if (geometry::meshesCross(*im.exact[a], *im.exact[b], X_AB)) return true;
    if (im.exact[a]->inside(X_AB * im.exact[b]->triangles[0][0]) ||
        im.exact[b]->inside(X_AB.inverse() * im.exact[a]->triangles[0][0]))
      return true;
  }
  if (!(cutoff > 0)) return false;
  const geometry::MeshHit hit = geometry::meshDistance(*im.exact[a], *im.exact[b], X_AB, cutoff, kMeshTolerance,
                                                        X_AW * d.p_a, X_BW * d.p_b);
  if (hit.crossing) {
    d.distance = std::min(d.distance, 0.0);
    return true;
  }
  if (!(hit.distance < cutoff)) return false;
  d.distance = hit.distance;
  d.p_a = data.X_WL[a] * hit.pa;
  d.p_b = data.X_WL[a] * hit.pb;
  return true;
}

LinkPairDistance SelfCollision::distance(const KinematicsData& data, int link_a, int link_b) const {
  LinkPairDistance d;
  d.distance = kInf;
  double lower;
  int wa, wb;
  Scratch& s = scratch();
  s.begin(impl_->pieces.size());
  const auto& pa = s.pieces(link_a, impl_->pieces.at(link_a), data.X_WL[link_a]);
  const auto& pb = s.pieces(link_b, impl_->pieces.at(link_b), data.X_WL[link_b]);
  if (linkDistance(pa, pb, linkBoundOf(*impl_, data, link_a), linkBoundOf(*impl_, data, link_b), kInf, 0, d, lower,
                   wa, wb))
    settle(data, link_a, link_b, kInf, wa, wb, d);
  d.link_a = link_a;
  d.link_b = link_b;
  return d;
}

std::vector<LinkPairDistance> SelfCollision::closePairs(const KinematicsData& data, double margin) const {
  std::vector<LinkPairDistance> close;
  closePairs(data, pairs_, margin, close);
  return close;
}

void SelfCollision::closePairs(const KinematicsData& data, const std::vector<std::pair<int, int>>& pairs,
                               double margin, std::vector<LinkPairDistance>& close, CollisionCache* cache) const {
  close.clear();
  const Impl& im = *impl_;
  const int nlinks = static_cast<int>(im.pieces.size());
  // A link's pose for motion: in its hand root's frame for hand links.
  auto motionPose = [&](int l) {
    const int root = im.hand_root[l];
    return root < 0 ? data.X_WL[l] : Eigen::Isometry3d(data.X_WL[root].inverse() * data.X_WL[l]);
  };
  if (cache) {
    if (cache->owner != &pairs || cache->key.size() != pairs.size()) {
      *cache = CollisionCache();
      cache->owner = &pairs;
      cache->key.assign(pairs.size(), -kInf);
      cache->same_hand.resize(pairs.size());
      for (std::size_t i = 0; i < pairs.size(); ++i) {
        const auto [a, b] = pairs[i];
        cache->same_hand[i] = im.hand_root[a] >= 0 && im.hand_root[a] == im.hand_root[b];
      }
      cache->last_world.resize(nlinks);
      cache->last_hand.resize(nlinks);
      cache->motion_world.assign(nlinks, 0.0);
      cache->motion_hand.assign(nlinks, 0.0);
      // Only the links of the list are tracked (a hand's pairs: its links).
      std::vector<unsigned char> used(nlinks, 0);
      for (const auto& [a, b] : pairs) used[a] = used[b] = 1;
      for (int l = 0; l < nlinks; ++l)
        if (used[l] && !im.pieces[l].empty()) cache->links.push_back(l);
      for (std::size_t i = 0; i < pairs.size(); ++i) cache->world_motion |= !cache->same_hand[i];
    }
    for (int l : cache->links) {
      const Eigen::Isometry3d& X = data.X_WL[l];
      const Eigen::Isometry3d Xh = motionPose(l);
      if (cache->primed) {
        if (cache->world_motion)
          cache->motion_world[l] += motionBound(cache->last_world[l], X, im.centre_L[l], im.radius[l]);
        cache->motion_hand[l] += motionBound(cache->last_hand[l], Xh, im.centre_L[l], im.radius[l]);
      }
      cache->last_world[l] = X;
      cache->last_hand[l] = Xh;
    }
    cache->primed = true;
  }
  const double slack = cache ? kCacheSlack : 0.0;
  Scratch& s = scratch();
  s.begin(im.pieces.size());
  LinkPairDistance d;
  for (std::size_t i = 0; i < pairs.size(); ++i) {
    const auto [a, b] = pairs[i];
    // Hand links of one hand move together with it; a pair across hands
    // or with the body counts both links' world motion. The pair sleeps
    // while its bound, less the motion since, stays above the margin.
    double moved = 0;
    if (cache) {
      const std::vector<double>& motion = cache->same_hand[i] ? cache->motion_hand : cache->motion_world;
      moved = motion[a] + motion[b];
      if (cache->key[i] - moved > margin) continue;
    }
    const LinkBound la = linkBoundOf(im, data, a), lb = linkBoundOf(im, data, b);
    double gap = (la.centre - lb.centre).norm() - la.radius - lb.radius;
    if (gap <= margin)
      gap = std::max(gap, boxGap(la.X_WL->linear(), *la.X_WL * la.box_centre, la.box_half, lb.X_WL->linear(),
                                 *lb.X_WL * lb.box_centre, lb.box_half));
    double lower = gap;
    int wa, wb;
    if (gap <= margin &&
        linkDistance(s.pieces(a, im.pieces[a], data.X_WL[a]), s.pieces(b, im.pieces[b], data.X_WL[b]), la,
                     lb, margin, slack, d, lower, wa, wb) &&
        settle(data, a, b, margin, wa, wb, d)) {
      d.link_a = a;
      d.link_b = b;
      close.push_back(d);
    }
    if (cache) cache->key[i] = std::max(lower, gap) + moved;
  }
}

}  // namespace egotwin::twin
