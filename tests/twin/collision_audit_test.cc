#include "twin/collision_audit.h"

#include <gtest/gtest.h>

#include <random>
#include <set>

#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"
#include "twin/errors.h"
#include "twin/hand_poses.h"

namespace egotwin::twin {
namespace {

std::set<std::string> contactNames(const RobotModel& m, const std::vector<LinkPairDistance>& close) {
  std::set<std::string> s;
  for (const auto& d : close) s.insert(m.link_name[d.link_a] + "/" + m.link_name[d.link_b]);
  return s;
}

std::vector<LinkPairDistance> contactsAt(const CollisionAudit& audit, const Eigen::VectorXd& q) {
  KinematicsData data(audit.model());
  forwardKinematics(audit.model(), q, data);
  std::vector<LinkPairDistance> close;
  audit.check(data, 0.0, close);
  return close;
}

TEST(CollisionAudit, PairsAreClassedByHand) {
  const auto model = test::preset("r1pro_tesollo");
  const CollisionAudit audit(model, {});
  std::map<PairKind, int> kinds;
  for (const auto& p : audit.pairs()) {
    ++kinds[p.kind];
    const std::string &a = model->link_name[p.link_a], &b = model->link_name[p.link_b];
    const bool ha = !audit.handOf(p.link_a).empty(), hb = !audit.handOf(p.link_b).empty();
    EXPECT_TRUE(ha || hb) << a << " " << b;  // the robot's own pairs are not audited
    if (p.kind == PairKind::kFingerPalm) {
      EXPECT_TRUE(a.find("palm") != std::string::npos || b.find("palm") != std::string::npos ||
                  a.find("base") != std::string::npos || b.find("base") != std::string::npos ||
                  a.find("mount") != std::string::npos || b.find("mount") != std::string::npos)
          << a << " " << b;
    }
    if (p.kind == PairKind::kHandHand) {
      EXPECT_NE(audit.handOf(p.link_a), audit.handOf(p.link_b));
    }
  }
  for (PairKind k : {PairKind::kFingerFinger, PairKind::kFingerPalm, PairKind::kHandHand, PairKind::kHandBody})
    EXPECT_GT(kinds[k], 0) << toString(k);
}

TEST(CollisionAudit, KnownPosesTouchWhereTheyShould) {
  struct Case {
    const char* preset;
    const char* poses;
  } cases[] = {{"r1pro_tesollo", "/models/dg5f/poses.yaml"}, {"r1pro_inspire", "/models/inspire/poses.yaml"}};
  for (const auto& c : cases) {
    const auto model = test::preset(c.preset);
    const CollisionAudit audit(model);
    const auto poses = loadHandPoses(test::assetsDir() + c.poses);
    Eigen::VectorXd q = model->neutralConfiguration();
    applyHandPose(*model, findHandPose(poses, "open", c.poses), q);
    for (const auto& d : contactsAt(audit, q)) {
      // The left Inspire's one known exception (embedded_models_test.cc).
      if (model->link_name[d.link_a] == "L_hand_base_link" && model->link_name[d.link_b] == "L_thumb_proximal" &&
          d.distance > -0.002)
        continue;
      ADD_FAILURE() << c.preset << " open hand: " << model->link_name[d.link_a] << " / " << model->link_name[d.link_b];
    }
    for (const char* name : {"fist", "pinch"}) {
      Eigen::VectorXd qp = model->neutralConfiguration();
      applyHandPose(*model, findHandPose(poses, name, c.poses), qp);
      // The known poses put tips exactly on their targets: a 0.5 mm margin.
      KinematicsData data(*model);
      forwardKinematics(*model, qp, data);
      std::vector<LinkPairDistance> close;
      audit.check(data, 0.0005, close);
      ASSERT_FALSE(close.empty()) << c.preset << " " << name;
      int palm = 0, finger = 0;
      for (const auto& d : close) {
        const PairKind k = audit.kind(d.link_a, d.link_b);
        palm += k == PairKind::kFingerPalm;
        finger += k == PairKind::kFingerFinger;
      }
      if (std::string(name) == "fist") {
        EXPECT_GE(palm, 3) << c.preset;  // tips on the palm, both hands
      } else {
        EXPECT_GE(finger, 2) << c.preset;  // thumb on index, both hands
      }
    }
  }
}

TEST(CollisionAudit, AWrongMappingDrivingFingersThroughEachOtherIsCaught) {
  const auto model = test::preset("r1pro_tesollo");
  const CollisionAudit audit(model);
  Eigen::VectorXd q = model->neutralConfiguration();
  // Index spread toward the little finger, middle toward the thumb: each
  // to its stop, the two fingers cross.
  q[model->qIndex("rj_dg_2_1")] = model->q_upper[model->qIndex("rj_dg_2_1")];
  q[model->qIndex("rj_dg_3_1")] = model->q_lower[model->qIndex("rj_dg_3_1")];
  const auto close = contactsAt(audit, q);
  const auto names = contactNames(*model, close);
  bool index_middle = false;
  for (const auto& n : names) index_middle |= n.find("rl_dg_2_") != std::string::npos && n.find("rl_dg_3_") != std::string::npos;
  EXPECT_TRUE(index_middle) << "contacts: " << ::testing::PrintToString(names);
  // Every contact is of the two fingers (with each other, or a knuckle
  // housing against the palm).
  for (const auto& d : close) {
    EXPECT_LT(d.distance, 0.0);
    const std::string a = model->link_name[d.link_a], b = model->link_name[d.link_b];
    EXPECT_TRUE(a.find("rl_dg_2_") != std::string::npos || a.find("rl_dg_3_") != std::string::npos ||
                b.find("rl_dg_2_") != std::string::npos || b.find("rl_dg_3_") != std::string::npos)
        << a << " / " << b;
    EXPECT_NE(audit.kind(d.link_a, d.link_b), PairKind::kHandHand);
  }
}

TEST(CollisionAudit, CacheGivesTheUncachedResultOnAStream) {
  for (const char* preset : {"r1pro_tesollo", "r1pro_inspire"}) {
    const auto model = test::preset(preset);
    const CollisionAudit audit(model);
    std::mt19937 rng(4);
    const Eigen::VectorXd a = test::randomConfiguration(*model, rng, 0.3), b = test::randomConfiguration(*model, rng, 0.3);
    KinematicsData data(*model);
    CollisionCache cache;
    std::vector<LinkPairDistance> cached, plain;
    int contacts = 0;
    for (int i = 0; i < 400; ++i) {
      const double s = 0.5 - 0.5 * std::cos(2 * M_PI * i / 200.0);
      Eigen::VectorXd q = a + s * (b - a);
      model->applyMimic(q);
      forwardKinematics(*model, q, data);
      audit.check(data, 0.001, cached, &cache);
      audit.check(data, 0.001, plain);
      ASSERT_EQ(cached.size(), plain.size()) << preset << " frame " << i;
      for (size_t k = 0; k < plain.size(); ++k) {
        EXPECT_EQ(cached[k].link_a, plain[k].link_a);
        EXPECT_EQ(cached[k].link_b, plain[k].link_b);
        EXPECT_EQ(cached[k].distance, plain[k].distance);
      }
      contacts += static_cast<int>(plain.size());
    }
    RecordProperty(std::string(preset) + "_contacts", contacts);
  }
}

TEST(CollisionAudit, AllowedPairsFile) {
  const auto model = test::preset("r1pro_tesollo");
  test::TempDir dir;
  const CollisionAudit all(model, {});
  const auto& first = all.pairs().front();
  const std::string path = dir.write(
      "allowed.yaml", allowedPairsYaml({{model->link_name[first.link_a], model->link_name[first.link_b], "test"}},
                                       "for a test"));
  const auto allowed = loadAllowedPairs(path);
  ASSERT_EQ(allowed.size(), 1u);
  const CollisionAudit fewer(model, allowed);
  EXPECT_EQ(fewer.pairs().size() + 1, all.pairs().size());
  EXPECT_EQ(fewer.allowedCount(), 1);
  EXPECT_THROW(CollisionAudit(model, {{"no_such_link", "rl_dg_palm", ""}}), ModelError);
  const std::string bad = dir.write("bad.yaml", "pairs:\n  - {a: x, c: y}\n");
  try {
    loadAllowedPairs(bad);
    FAIL();
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("line 2"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace egotwin::twin
