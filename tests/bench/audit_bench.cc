// egotwin-bench audit: the self-collision audit.
//
// Top level: the bimanual audit of r1pro_tesollo on the embedded models
// (finger-finger, finger-palm, hand-hand, hand-body pairs) over a 100 Hz
// stream: glove waypoints every 0.5 s through manus_dg5f_egopi for both
// hands and arm waypoints every 1.5 s, cosine-interpolated, FK done
// beforehand. `ours`: CollisionAudit::check at margin 0 with one
// CollisionCache for the stream, one core. `repair`: each frame's pose
// repaired (twin/pose_repair.h, its defaults), one core. `fcl`: FCL 0.7 on the same pairs
// and the same pieces (fcl::Sphere, Capsule, Box: what SelfCollision uses),
// collide() with contacts (the depth ours also gives), once through FCL's
// dynamic AABB tree broadphase and once pair by pair; the faster is `fcl`.
//
// `vendor.`: the DG-5F's vendor collision meshes. decomposition_s: the
// vendor r1pro_tesollo audit built with an empty decomposition cache
// (every mesh of robot and hands decomposed); cached_build_s: built again
// from that cache. Then 10,000 configurations of the right hand (half
// uniform in its limits, half random glove values through the hand map):
// contacts against FCL's collide() on the meshes (BVH, OBBRSS), distances
// of pairs FCL finds apart (within 2 cm) against FCL's mesh distance, and
// the time per pose of both contact checks over every pair.
#include <fcl/broadphase/broadphase_dynamic_AABB_tree.h>

#include <iostream>
#include <random>

#include "tests/bench/bench_support.h"
#include "tests/support/fcl_reference.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"
#include "twin/collision_audit.h"
#include "twin/pose_repair.h"

namespace egotwin::bench {
namespace {

using nlohmann::json;
using twin::KinematicsData;
using twin::LinkPairDistance;

const int kVendorConfigurations = std::getenv("EGOTWIN_BENCH_AUDIT_POSES")
                                      ? std::atoi(std::getenv("EGOTWIN_BENCH_AUDIT_POSES"))
                                      : 10000;
constexpr double kRate = 100;          // Hz
constexpr double kSeconds = 30;        // of stream
constexpr double kGloveStep = 0.5;     // s between glove waypoints
constexpr double kArmStep = 1.5;       // s between arm waypoints

double cosineBlend(double a, double b, double s) { return a + (b - a) * (0.5 - 0.5 * std::cos(M_PI * s)); }

// The stream's link poses, frame by frame (and its configurations, into `qs`).
std::vector<KinematicsData> bimanualStream(std::shared_ptr<const twin::RobotModel> model,
                                           const twin::CollisionAudit& audit, std::vector<Eigen::VectorXd>* qs = nullptr) {
  const twin::RobotModel& m = *model;
  std::mt19937 rng(20261215);
  test::GlovePoses left(model, twin::HandSide::kLeft), right(model, twin::HandSide::kRight);
  const int frames = static_cast<int>(kSeconds * kRate);
  auto waypoints = [&](double step) { return static_cast<int>(kSeconds / step) + 2; };
  std::vector<retarget::GloveValues> glove_l, glove_r;
  for (int k = 0; k < waypoints(kGloveStep); ++k) {
    glove_l.push_back(test::GlovePoses::randomGlove(rng));
    glove_r.push_back(test::GlovePoses::randomGlove(rng));
  }
  // Arm waypoints in the middle half of each arm joint's range, where no
  // hand touches the body or the other hand.
  std::vector<int> arm;
  for (const char* g : {"left_arm", "right_arm"})
    for (int c : m.groups.at(g)) arm.push_back(c);
  std::vector<Eigen::VectorXd> arms;
  KinematicsData data(m);
  std::vector<LinkPairDistance> close;
  while (static_cast<int>(arms.size()) < waypoints(kArmStep)) {
    Eigen::VectorXd q = m.neutralConfiguration();
    for (int c : arm) {
      const double lo = m.q_lower[c], hi = m.q_upper[c], mid = (lo + hi) / 2, half = (hi - lo) / 4;
      q[c] = std::uniform_real_distribution<double>(mid - half, mid + half)(rng);
    }
    twin::forwardKinematics(m, q, data);
    audit.check(data, 0.02, close);
    const bool clear = std::none_of(close.begin(), close.end(), [&](const LinkPairDistance& d) {
      const twin::PairKind k = audit.kind(d.link_a, d.link_b);
      return k == twin::PairKind::kHandBody || k == twin::PairKind::kHandHand;
    });
    if (clear) arms.push_back(q);
  }
  std::vector<KinematicsData> out;
  out.reserve(frames);
  for (int f = 0; f < frames; ++f) {
    const double t = f / kRate;
    Eigen::VectorXd q = m.neutralConfiguration();
    const int ka = static_cast<int>(t / kArmStep);
    const double sa = t / kArmStep - ka;
    for (int c : arm) q[c] = cosineBlend(arms[ka][c], arms[ka + 1][c], sa);
    const int kg = static_cast<int>(t / kGloveStep);
    const double sg = t / kGloveStep - kg;
    retarget::GloveValues gl, gr;
    for (int i = 0; i < retarget::kGloveValues; ++i) {
      gl[i] = cosineBlend(glove_l[kg][i], glove_l[kg + 1][i], sg);
      gr[i] = cosineBlend(glove_r[kg][i], glove_r[kg + 1][i], sg);
    }
    left.apply(gl, q);
    right.apply(gr, q);
    twin::forwardKinematics(m, q, data);
    out.push_back(data);
    if (qs) qs->push_back(q);
  }
  return out;
}

// FCL over the audit's pairs: one collision object per piece.
class FclAudit {
 public:
  explicit FclAudit(const twin::CollisionAudit& audit) : audit_(audit) {
    const twin::SelfCollision& sc = audit.geometry();
    const int n = static_cast<int>(sc.model().link_name.size());
    pair_index_.assign(static_cast<std::size_t>(n) * n, -1);
    std::vector<bool> used(n, false);
    const auto& pairs = audit.linkPairs();
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      pair_index_[pairs[i].first * n + pairs[i].second] = pair_index_[pairs[i].second * n + pairs[i].first] =
          static_cast<int>(i);
      used[pairs[i].first] = used[pairs[i].second] = true;
    }
    link_objects_.resize(n);
    for (int l = 0; l < n; ++l) {
      if (!used[l]) continue;
      for (const auto& p : sc.pieces(l)) {
        auto object = std::make_unique<fcl::CollisionObjectd>(test::fclPiece(p));
        object->setUserData(reinterpret_cast<void*>(static_cast<std::intptr_t>(l)));
        link_objects_[l].push_back(static_cast<int>(objects_.size()));
        objects_.push_back(std::move(object));
        X_LG_.push_back(p.X_LG);
        link_of_.push_back(l);
      }
    }
    for (auto& o : objects_) manager_.registerObject(o.get());
    manager_.setup();
    request_.enable_contact = true;
    depth_.assign(pairs.size(), 0);
    hit_.assign(pairs.size(), 0);
  }

  void place(const KinematicsData& data) {
    for (std::size_t i = 0; i < objects_.size(); ++i) {
      const Eigen::Isometry3d X = data.X_WL[link_of_[i]] * X_LG_[i];
      objects_[i]->setTransform(X.linear(), X.translation());
      objects_[i]->computeAABB();
    }
  }

  // Contacts of the audited pairs: (pair index, depth), through the broadphase.
  void checkBroadphase(const KinematicsData& data, std::vector<std::pair<int, double>>& contacts) {
    place(data);
    manager_.update();
    touched_.clear();
    manager_.collide(this, &FclAudit::callback);
    finish(contacts);
  }

  // The same, pair by pair: every piece pair of every audited link pair.
  void checkPairwise(const KinematicsData& data, std::vector<std::pair<int, double>>& contacts) {
    place(data);
    touched_.clear();
    const auto& pairs = audit_.linkPairs();
    for (std::size_t i = 0; i < pairs.size(); ++i)
      for (int oa : link_objects_[pairs[i].first])
        for (int ob : link_objects_[pairs[i].second]) narrow(objects_[oa].get(), objects_[ob].get(), static_cast<int>(i));
    finish(contacts);
  }

 private:
  static bool callback(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, void* self) {
    auto* me = static_cast<FclAudit*>(self);
    const int n = static_cast<int>(me->link_objects_.size());
    const auto la = static_cast<int>(reinterpret_cast<std::intptr_t>(o1->getUserData()));
    const auto lb = static_cast<int>(reinterpret_cast<std::intptr_t>(o2->getUserData()));
    const int pair = me->pair_index_[la * n + lb];
    if (pair >= 0) me->narrow(o1, o2, pair);
    return false;  // every pair, never stop early
  }

  void narrow(fcl::CollisionObjectd* o1, fcl::CollisionObjectd* o2, int pair) {
    if (!o1->getAABB().overlap(o2->getAABB())) return;
    fcl::CollisionResultd result;
    fcl::collide(o1, o2, request_, result);
    if (!result.isCollision()) return;
    const double depth = result.getContact(0).penetration_depth;
    if (!hit_[pair]) {
      hit_[pair] = 1;
      depth_[pair] = depth;
      touched_.push_back(pair);
    } else {
      depth_[pair] = std::max(depth_[pair], depth);
    }
  }

  void finish(std::vector<std::pair<int, double>>& contacts) {
    contacts.clear();
    std::sort(touched_.begin(), touched_.end());
    for (int p : touched_) {
      contacts.emplace_back(p, depth_[p]);
      hit_[p] = 0;
    }
  }

  const twin::CollisionAudit& audit_;
  std::vector<std::unique_ptr<fcl::CollisionObjectd>> objects_;
  std::vector<Eigen::Isometry3d> X_LG_;
  std::vector<int> link_of_;
  std::vector<std::vector<int>> link_objects_;
  std::vector<int> pair_index_;
  fcl::DynamicAABBTreeCollisionManagerd manager_;
  fcl::CollisionRequestd request_;
  std::vector<double> depth_;
  std::vector<char> hit_;
  std::vector<int> touched_;
};

json bimanual() {
  const auto model = test::preset("r1pro_tesollo");
  const twin::CollisionAudit audit(model);
  std::vector<Eigen::VectorXd> qs;
  const std::vector<KinematicsData> frames = bimanualStream(model, audit, &qs);
  const int n = static_cast<int>(frames.size());
  json out;
  out["preset"] = "r1pro_tesollo (embedded models)";
  out["pairs"] = audit.pairs().size();
  out["frames"] = n;
  out["rate_hz"] = kRate;
  out["margin_m"] = 0.0;
  std::map<std::string, int> kinds;
  for (const auto& p : audit.pairs()) ++kinds[twin::toString(p.kind)];
  out["pairs_by_kind"] = kinds;

  // Ours: the stream with one cache, best of 5 runs.
  std::vector<LinkPairDistance> close;
  double best_s = 1e9;
  long our_contacts = 0;
  for (int run = 0; run < 5; ++run) {
    twin::CollisionCache cache;
    long contacts = 0;
    const auto start = Clock::now();
    for (const auto& data : frames) {
      audit.check(data, 0.0, close, &cache);
      contacts += static_cast<long>(close.size());
    }
    best_s = std::min(best_s, elapsedUs(start) * 1e-6);
    our_contacts = contacts;
  }
  // And without the cache, for scale.
  const auto uncached_start = Clock::now();
  for (const auto& data : frames) audit.check(data, 0.0, close);
  const double uncached_s = elapsedUs(uncached_start) * 1e-6;
  out["ours"] = {{"frames_per_s", n / best_s},
                 {"us_per_frame", best_s * 1e6 / n},
                 {"uncached_frames_per_s", n / uncached_s},
                 {"contacts", our_contacts}};

  // Repair (twin/pose_repair.h): each frame's pose repaired, pulled toward
  // the last repaired one, one core; best of 3 runs.
  {
    double repair_s = 1e9;
    int repaired = 0, failed = 0, after = 0;
    for (int run = 0; run < 3; ++run) {
      twin::PoseRepair repair(audit);
      Eigen::VectorXd previous;
      repaired = failed = after = 0;
      const auto start = Clock::now();
      for (const auto& q0 : qs) {
        Eigen::VectorXd q = q0;
        const twin::PoseRepairResult r = repair.repair(q, previous.size() ? &previous : nullptr);
        previous = q;
        repaired += r.changed;
        failed += r.failed;
        after += r.deepest_after > repair.options().allowed_depth;
      }
      repair_s = std::min(repair_s, elapsedUs(start) * 1e-6);
    }
    out["repair"] = {{"frames_per_s", n / repair_s},
                     {"us_per_frame", repair_s * 1e6 / n},
                     {"frames_repaired", repaired},
                     {"frames_failed", failed},
                     {"collision_frames_after", after}};
  }

  // FCL, same pairs and pieces.
  FclAudit fcl(audit);
  std::vector<std::pair<int, double>> contacts;
  double broad_s = 1e9, pairwise_s = 1e9;
  long fcl_contacts = 0;
  for (int run = 0; run < 2; ++run) {
    auto start = Clock::now();
    long count = 0;
    for (const auto& data : frames) {
      fcl.checkBroadphase(data, contacts);
      count += static_cast<long>(contacts.size());
    }
    broad_s = std::min(broad_s, elapsedUs(start) * 1e-6);
    fcl_contacts = count;
    start = Clock::now();
    for (const auto& data : frames) fcl.checkPairwise(data, contacts);
    pairwise_s = std::min(pairwise_s, elapsedUs(start) * 1e-6);
  }
  // Agreement, frame by frame: the same pairs in contact, and their depths
  // (FCL's are MPR's estimate for capsule-capsule and box-capsule pairs).
  long mismatched = 0;
  std::vector<double> depth_difference;
  const auto& pairs = audit.linkPairs();
  for (const auto& data : frames) {
    audit.check(data, 0.0, close);
    fcl.checkBroadphase(data, contacts);
    std::map<int, double> theirs(contacts.begin(), contacts.end());
    std::size_t k = 0;
    for (std::size_t i = 0; i < pairs.size(); ++i) {
      const bool ours_hit = k < close.size() && close[k].link_a == pairs[i].first && close[k].link_b == pairs[i].second;
      const auto it = theirs.find(static_cast<int>(i));
      if (ours_hit != (it != theirs.end())) ++mismatched;
      else if (ours_hit) depth_difference.push_back(std::abs(-close[k].distance - it->second));
      if (ours_hit) ++k;
    }
  }
  const double fcl_s = std::min(broad_s, pairwise_s);
  out["fcl"] = {{"frames_per_s", n / fcl_s},
                {"us_per_frame", fcl_s * 1e6 / n},
                {"broadphase_frames_per_s", n / broad_s},
                {"pairwise_frames_per_s", n / pairwise_s},
                {"contacts", fcl_contacts},
                {"query", "collide() with contacts, GST_LIBCCD; dynamic AABB tree broadphase or pair by pair"}};
  out["speedup_vs_fcl"] = fcl_s / best_s;
  out["agreement"] = {{"pair_frames_in_contact_for_one_only", mismatched},
                      {"median_depth_difference_mm", quantile(depth_difference, 0.5) * 1e3},
                      {"p99_depth_difference_mm", quantile(depth_difference, 0.99) * 1e3}};
  // FK per frame, for scale (not in the figures above).
  KinematicsData data(*model);
  Eigen::VectorXd q = model->neutralConfiguration();
  out["fk_us"] = medianUs(2000, [&] {
    q[0] += 1e-9;
    twin::forwardKinematics(*model, q, data);
  });
  return out;
}

json vendor() {
  json out;
  test::TempDir cache;
  twin::SelfCollisionOptions options;
  options.cache_dir = cache.path().string();
  const auto robot = test::preset("r1pro_tesollo", twin::ModelSource::kVendor);
  auto start = Clock::now();
  twin::SelfCollisionBuildStats cold;
  {
    const twin::SelfCollision sc(robot, options);
    cold = sc.buildStats();
  }
  out["decomposition_s"] = elapsedUs(start) * 1e-6;
  start = Clock::now();
  twin::SelfCollisionBuildStats warm;
  {
    const twin::SelfCollision sc(robot, options);
    warm = sc.buildStats();
  }
  out["cached_build_s"] = elapsedUs(start) * 1e-6;
  out["meshes"] = cold.meshes;
  out["meshes_read_from_cache"] = warm.from_cache;
  out["decomposition"] = {{"max_pieces", options.decomposition.max_pieces},
                          {"tolerance_mm", options.decomposition.tolerance * 1e3},
                          {"max_deviation_mm", cold.max_deviation * 1e3}};

  const auto hand = test::vendorUrdf("tesollo_dg5f/dg5f_right.urdf");
  const twin::SelfCollision sc(hand, options);
  int links = 0, pieces = 0, most = 0;
  for (std::size_t l = 0; l < hand->link_name.size(); ++l) {
    const int p = static_cast<int>(sc.pieces(static_cast<int>(l)).size());
    if (p == 0) continue;
    ++links;
    pieces += p;
    most = std::max(most, p);
  }
  out["pieces_per_link"] = static_cast<double>(pieces) / links;
  out["pieces_per_link_max"] = most;
  out["hand_pairs"] = sc.pairs().size();
  const auto qs = test::dg5fConfigurations(hand, kVendorConfigurations, 20261216);
  const int threads = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  test::FclComparison c = test::compareWithFcl(sc, qs, 0.02, threads);
  out["configurations"] = c.configurations;
  out["fcl_contacts"] = c.fcl_contacts;
  out["our_contacts"] = c.our_contacts;
  out["precision"] = c.precision();
  out["recall"] = c.recall();
  out["separated_pairs_within_2cm"] = c.separated_near;
  out["contained_pairs"] = c.contained;  // ours in contact, one mesh inside the other: FCL finds them apart
  out["max_separated_distance_error_mm"] = c.max_separated_error * 1e3;
  out["p99_separated_distance_error_mm"] = quantile(c.separated_errors, 0.99) * 1e3;
  out["fcl_mesh_ms_per_pose"] = c.fcl_seconds * 1e3 / c.configurations;
  out["ours_ms_per_pose"] = c.our_seconds * 1e3 / c.configurations;
  out["worst_separated"] = c.worst_separated;
  out["worst_false_contact"] = c.worst_false_contact;
  return out;
}

}  // namespace

json benchAudit() {
  json out = bimanual();
  if (test::vendorModels().empty())
    std::cerr << "egotwin-bench: vendor models not found (EGOTWIN_VENDOR_MODELS): no vendor figures\n";
  else
    out["vendor"] = vendor();
  return out;
}

}  // namespace egotwin::bench
