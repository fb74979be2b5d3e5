// The embedded models (assets/models/) against the vendor URDFs they were
// derived from, and their known poses on their own geometry.
#include <gtest/gtest.h>

#include <random>

#include "tests/support/test_support.h"
#include "twin/hand_poses.h"
#include "twin/kinematics.h"
#include "twin/self_collision.h"
#include "twin/urdf_loader.h"

namespace egotwin::twin {
namespace {

struct Hand {
  const char* embedded;  // under assets/models/
  const char* vendor;    // under the vendor models
  const char* poses;     // under assets/models/
  std::vector<std::string> palm;
  std::vector<std::vector<std::string>> fist_tips;  // per finger that closes onto the palm
  std::vector<std::string> thumb_tip, index_tip;
};

const std::vector<Hand>& hands() {
  static const std::vector<Hand> h = {
      {"dg5f/dg5f_right.urdf", "tesollo_dg5f/dg5f_right.urdf", "dg5f/poses.yaml", {"rl_dg_palm"},
       {{"rl_dg_2_4", "rl_dg_2_tip"}, {"rl_dg_3_4", "rl_dg_3_tip"}, {"rl_dg_4_4", "rl_dg_4_tip"}},
       {"rl_dg_1_4", "rl_dg_1_tip"}, {"rl_dg_2_4", "rl_dg_2_tip"}},
      {"dg5f/dg5f_left.urdf", "tesollo_dg5f/dg5f_left.urdf", "dg5f/poses.yaml", {"ll_dg_palm"},
       {{"ll_dg_2_4", "ll_dg_2_tip"}, {"ll_dg_3_4", "ll_dg_3_tip"}, {"ll_dg_4_4", "ll_dg_4_tip"}},
       {"ll_dg_1_4", "ll_dg_1_tip"}, {"ll_dg_2_4", "ll_dg_2_tip"}},
      {"inspire/inspire_hand_right.urdf", "inspire_rh56_unitree/inspire_hand_right.urdf",
       "inspire/poses.yaml", {"R_hand_base_link"},
       {{"R_index_intermediate"}, {"R_middle_intermediate"}, {"R_ring_intermediate"}, {"R_pinky_intermediate"}},
       {"R_thumb_distal"}, {"R_index_intermediate"}},
      {"inspire/inspire_hand_left.urdf", "inspire_rh56_unitree/inspire_hand_left.urdf",
       "inspire/poses.yaml", {"L_hand_base_link"},
       {{"L_index_intermediate"}, {"L_middle_intermediate"}, {"L_ring_intermediate"}, {"L_pinky_intermediate"}},
       {"L_thumb_distal"}, {"L_index_intermediate"}},
  };
  return h;
}

std::string embeddedFile(const std::string& relative) { return test::assetsDir() + "/models/" + relative; }

std::shared_ptr<const RobotModel> embedded(const std::string& relative) {
  return compile(loadUrdf(embeddedFile(relative), {}));
}

// The same q by joint name on another model with the same joints.
Eigen::VectorXd carry(const RobotModel& from, const Eigen::VectorXd& q, const RobotModel& to) {
  Eigen::VectorXd out = to.neutralConfiguration();
  for (int c = 0; c < from.nq; ++c) {
    const int j = to.findJoint(from.joint_name[from.q_joint[c]]);
    if (j >= 0) out[to.joint_q[j]] = q[c];
  }
  return out;
}

std::vector<int> tipLinks(const RobotModel& m) {
  std::vector<int> tips;
  for (std::size_t l = 0; l < m.link_name.size(); ++l)
    if (m.link_name[l].find("tip") != std::string::npos) tips.push_back(static_cast<int>(l));
  return tips;
}

// Per finger, the distances between successive joint origins from the palm
// to the tip, at q = 0.
TEST(EmbeddedModels, FingerJointDistancesWithinTenPercentOfVendor) {
  EGOTWIN_REQUIRE_VENDOR();
  for (const Hand& hand : hands()) {
    SCOPED_TRACE(hand.embedded);
    const auto ours = embedded(hand.embedded);
    const auto theirs = test::vendorUrdf(hand.vendor);
    KinematicsData a(*ours), b(*theirs);
    forwardKinematics(*ours, ours->neutralConfiguration(), a);
    forwardKinematics(*theirs, carry(*ours, ours->neutralConfiguration(), *theirs), b);
    int segments = 0;
    for (int tip : tipLinks(*ours)) {
      for (int l = tip; ours->link_parent[l] >= 0 && ours->link_joint[l] >= 0; l = ours->link_parent[l]) {
        const int p = ours->link_parent[l];
        const double d_ours = (a.X_WL[l].translation() - a.X_WL[p].translation()).norm();
        const int tl = theirs->linkIndex(ours->link_name[l]), tp = theirs->linkIndex(ours->link_name[p]);
        const double d_theirs = (b.X_WL[tl].translation() - b.X_WL[tp].translation()).norm();
        if (d_theirs < 1e-6) continue;
        EXPECT_LT(std::abs(d_ours - d_theirs), 0.1 * d_theirs) << ours->link_name[p] << " -> " << ours->link_name[l];
        ++segments;
      }
    }
    EXPECT_GE(segments, 10);
  }
}

TEST(EmbeddedModels, FingertipsWithinTenMillimetresOfVendorOver1000Configurations) {
  EGOTWIN_REQUIRE_VENDOR();
  for (const Hand& hand : hands()) {
    SCOPED_TRACE(hand.embedded);
    const auto ours = embedded(hand.embedded);
    const auto theirs = test::vendorUrdf(hand.vendor);
    KinematicsData a(*ours), b(*theirs);
    std::mt19937 rng(17);
    double worst = 0;
    const auto tips = tipLinks(*ours);
    ASSERT_EQ(tips.size(), 5u);
    for (int trial = 0; trial < 1000; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(*theirs, rng);
      forwardKinematics(*theirs, q, b);
      forwardKinematics(*ours, carry(*theirs, q, *ours), a);
      for (int tip : tips) {
        const Eigen::Vector3d p_ours = a.X_WL[0].inverse() * a.X_WL[tip].translation();
        const int t = theirs->linkIndex(ours->link_name[tip]);
        const Eigen::Vector3d p_theirs = b.X_WL[0].inverse() * b.X_WL[t].translation();
        worst = std::max(worst, (p_ours - p_theirs).norm());
      }
    }
    EXPECT_LT(worst, 0.010);
    RecordProperty(std::string(hand.embedded) + "_tip_error_m", std::to_string(worst));
  }
}

// Every link of the embedded presets that the vendor presets also have
// (torso, arms, head camera, hands) sits where the vendor's does.
TEST(EmbeddedModels, PresetKinematicsEqualVendorTo1e9) {
  EGOTWIN_REQUIRE_VENDOR();
  for (const char* preset : {"r1pro_tesollo", "r1pro_inspire"}) {
    SCOPED_TRACE(preset);
    const auto ours = test::preset(preset, ModelSource::kEmbedded);
    const auto theirs = test::preset(preset, ModelSource::kVendor);
    KinematicsData a(*ours), b(*theirs);
    std::mt19937 rng(23);
    double worst_p = 0, worst_r = 0;
    int compared = 0;
    for (int trial = 0; trial < 1000; ++trial) {
      const Eigen::VectorXd q = test::randomConfiguration(*ours, rng);
      forwardKinematics(*ours, q, a);
      forwardKinematics(*theirs, carry(*ours, q, *theirs), b);
      for (std::size_t l = 0; l < ours->link_name.size(); ++l) {
        const int t = theirs->findLink(ours->link_name[l]);
        ASSERT_GE(t, 0) << ours->link_name[l];
        worst_p = std::max(worst_p, (a.X_WL[l].translation() - b.X_WL[t].translation()).norm());
        worst_r = std::max(worst_r, Eigen::AngleAxisd(a.X_WL[l].linear().transpose() * b.X_WL[t].linear()).angle());
        ++compared;
      }
    }
    EXPECT_LT(worst_p, 1e-9);
    EXPECT_LT(worst_r, 1e-9);
    EXPECT_GE(compared, 1000 * 58);  // 58 links on the Inspire preset, 78 on the DG-5F one
    // Same joint limits, for the joints that drive the arms and the torso.
    for (const char* group : {"torso", "left_arm", "right_arm", "left_hand", "right_hand"})
      for (int c : ours->groups.at(group)) {
        const int tc = theirs->qIndex(ours->joint_name[ours->q_joint[c]]);
        EXPECT_EQ(ours->q_lower[c], theirs->q_lower[tc]);
        EXPECT_EQ(ours->q_upper[c], theirs->q_upper[tc]);
      }
  }
}

double closest(const SelfCollision& sc, const KinematicsData& d, const std::vector<std::string>& a,
               const std::vector<std::string>& b) {
  double best = std::numeric_limits<double>::infinity();
  for (const auto& x : a)
    for (const auto& y : b)
      best = std::min(best, sc.distance(d, sc.model().linkIndex(x), sc.model().linkIndex(y)).distance);
  return best;
}

TEST(EmbeddedModels, KnownPosesOpenFistPinch) {
  for (const Hand& hand : hands()) {
    SCOPED_TRACE(hand.embedded);
    const auto m = embedded(hand.embedded);
    const SelfCollision sc(m);
    const auto poses = loadHandPoses(embeddedFile(hand.poses));
    KinematicsData d(*m);
    auto at = [&](const char* name) {
      Eigen::VectorXd q = m->neutralConfiguration();
      const HandPose& pose = findHandPose(poses, name, hand.poses);
      EXPECT_TRUE(pose.joints.empty() || applyHandPose(*m, pose, q) > 0) << name;
      forwardKinematics(*m, q, d);
    };
    auto deepest = [&] {
      double worst = 0;
      for (const auto& p : sc.closePairs(d, 0)) worst = std::min(worst, p.distance);
      return worst;
    };

    at("open");
    for (const auto& p : sc.closePairs(d, 0)) {
      // One known exception (docs/models.md): the left Inspire's base keeps
      // a piece round its thumb's root that the decomposition cannot split,
      // 1.7 mm into the thumb's proximal link where the meshes are 0.4 mm apart.
      if (m->link_name[p.link_a] == "L_hand_base_link" && m->link_name[p.link_b] == "L_thumb_proximal" &&
          p.distance > -0.002)
        continue;
      ADD_FAILURE() << "open hand: " << m->link_name[p.link_a] << " touches " << m->link_name[p.link_b]
                    << " (" << p.distance << " m)";
    }

    at("fist");
    Eigen::VectorXd q_fist = m->neutralConfiguration();
    applyHandPose(*m, findHandPose(poses, "fist", hand.poses), q_fist);
    for (const auto& tip : hand.fist_tips) {
      const double gap = closest(sc, d, tip, hand.palm);
      // A finger stops at its tip on the palm, or at its limits short of it.
      bool at_limits = true;
      for (int l = m->linkIndex(tip[0]); l >= 0 && m->link_joint[l] >= 0; l = m->link_parent[l]) {
        const int c = m->joint_q[m->link_joint[l]];
        if (c >= 0 && q_fist[c] != 0 && std::abs(q_fist[c] - m->q_upper[c]) > 1e-3 &&
            std::abs(q_fist[c] - m->q_lower[c]) > 1e-3)
          at_limits = false;
      }
      if (!at_limits) EXPECT_LE(gap, 0.002) << tip[0] << " is off the palm";
      EXPECT_GE(gap, -0.002) << tip[0] << " is deep in the palm";
    }
    EXPECT_GE(deepest(), -0.002) << "fist";

    at("pinch");
    const double gap = closest(sc, d, hand.thumb_tip, hand.index_tip);
    EXPECT_LE(gap, 0.002);
    EXPECT_GE(gap, -0.002);
    EXPECT_GE(deepest(), -0.002) << "pinch";
  }
}

// Signed distances on primitives, against the closed forms.
TEST(SelfCollision, PrimitiveDistancesMatchClosedForms) {
  const std::string urdf = R"(<robot name="probe">
    <link name="root"><collision><geometry><sphere radius="0.1"/></geometry></collision></link>
    <link name="mid"/>
    <link name="tool"><collision><origin xyz="0 0 0.5"/><geometry><box size="0.2 0.2 0.2"/></geometry></collision>
      <collision><origin xyz="0.5 0 0"/><geometry><sphere radius="0.05"/></geometry></collision></link>
    <joint name="j1" type="prismatic"><parent link="root"/><child link="mid"/><axis xyz="0 0 1"/>
      <limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
    <joint name="j2" type="revolute"><parent link="mid"/><child link="tool"/><axis xyz="0 0 1"/>
      <limit lower="-3.2" upper="3.2" effort="1" velocity="1"/></joint>
  </robot>)";
  const auto m = compile(parseUrdf(urdf, "probe.urdf", {}));
  const SelfCollision sc(m);
  ASSERT_EQ(sc.pairs().size(), 1u);  // root-tool; mid has no geometry
  KinematicsData d(*m);
  Eigen::VectorXd q(2);
  // Box face at z = 0.4 + j1 above a sphere of radius 0.1 at the origin;
  // the small sphere at (0.5 cos j2, 0.5 sin j2, j1) is farther.
  for (double j1 : {0.0, -0.2, -0.3, -0.35}) {
    q << j1, 0.7;
    forwardKinematics(*m, q, d);
    const auto r = sc.distance(d, 0, m->linkIndex("tool"));
    EXPECT_NEAR(r.distance, 0.4 + j1 - 0.1, 1e-6) << j1;
  }
  // Sphere to sphere: box far above.
  q << 0.9, 0.3;
  forwardKinematics(*m, q, d);
  const double expected = std::hypot(0.5, 0.9) - 0.1 - 0.05;
  EXPECT_NEAR(sc.distance(d, 0, m->linkIndex("tool")).distance, expected, 1e-6);
  EXPECT_TRUE(sc.closePairs(d, 0).empty());
  EXPECT_EQ(sc.closePairs(d, expected + 1e-3).size(), 1u);
}

}  // namespace
}  // namespace egotwin::twin
