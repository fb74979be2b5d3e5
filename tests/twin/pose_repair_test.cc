// Repair of mapped hand poses (twin/pose_repair.h), on the embedded
// r1pro_tesollo with the paper's map driven by random glove values: what
// it promises, checked against the audit's own geometry.
#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <random>

#include <nlohmann/json.hpp>

#include "tests/support/fcl_reference.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"
#include "twin/pose_repair.h"

namespace egotwin::twin {
namespace {

class PoseRepairTest : public ::testing::Test {
 protected:
  PoseRepairTest() : model_(test::preset("r1pro_tesollo")), audit_(model_) {}

  // A configuration with both hands mapped from random glove values.
  Eigen::VectorXd randomPose(std::mt19937& rng) {
    Eigen::VectorXd q = model_->neutralConfiguration();
    left_.apply(test::GlovePoses::randomGlove(rng), q);
    right_.apply(test::GlovePoses::randomGlove(rng), q);
    return q;
  }
  double deepest(const Eigen::VectorXd& q) {
    KinematicsData data(*model_);
    forwardKinematics(*model_, q, data);
    std::vector<LinkPairDistance> close;
    audit_.check(data, 0.0, close);
    double depth = 0;
    for (const auto& d : close) depth = std::max(depth, -d.distance);
    return depth;
  }

  std::shared_ptr<const RobotModel> model_;
  CollisionAudit audit_;
  test::GlovePoses left_{model_, HandSide::kLeft}, right_{model_, HandSide::kRight};
};

TEST_F(PoseRepairTest, ValidPoseComesBackUnchanged) {
  PoseRepair repair(audit_);
  Eigen::VectorXd q = model_->neutralConfiguration();
  ASSERT_LE(deepest(q), repair.options().allowed_depth);
  const Eigen::VectorXd before = q;
  const PoseRepairResult r = repair.repair(q);
  EXPECT_FALSE(r.changed);
  EXPECT_EQ(q, before);
}

// Random glove values (every flex 0-90 deg, spreads +-20 deg, both hands):
// harsher than any recording, most poses deep in collision.
TEST_F(PoseRepairTest, RepairsRandomGlovePosesWithinLimitsAndIsAProjection) {
  PoseRepair repair(audit_);
  std::mt19937 rng(20261224);
  int colliding = 0, failed = 0, unchanged_ok = 0;
  const int poses = 200;
  for (int i = 0; i < poses; ++i) {
    const Eigen::VectorXd q_map = randomPose(rng);
    Eigen::VectorXd q = q_map;
    const PoseRepairResult r = repair.repair(q);
    const double before = deepest(q_map), after = deepest(q);
    EXPECT_EQ(r.changed, before > repair.options().allowed_depth) << i;
    if (!r.changed) {
      // A valid pose comes back unchanged.
      EXPECT_EQ((q - q_map).cwiseAbs().maxCoeff(), 0.0) << i;
      ++unchanged_ok;
      continue;
    }
    ++colliding;
    failed += r.failed;
    EXPECT_NEAR(after, r.deepest_after, 1e-9) << i;
    if (!r.failed) {
      EXPECT_LE(after, repair.options().allowed_depth) << i;
    }
    // Within the limits; only the hands' coordinates moved.
    for (int c = 0; c < model_->nq; ++c) {
      EXPECT_GE(q[c], model_->q_lower[c] - 1e-12) << c;
      EXPECT_LE(q[c], model_->q_upper[c] + 1e-12) << c;
      if (model_->link_mount[model_->joint_child[model_->q_joint[c]]].empty()) {
        EXPECT_EQ(q[c], q_map[c]);
      }
    }
    // Repaired again: unchanged.
    Eigen::VectorXd again = q;
    const PoseRepairResult r2 = repair.repair(again);
    if (!r.failed) {
      EXPECT_FALSE(r2.changed) << i;
      EXPECT_LE((again - q).cwiseAbs().maxCoeff(), 1e-9) << i;
    }
  }
  RecordProperty("colliding", colliding);
  RecordProperty("failed", failed);
  EXPECT_GT(colliding, poses / 4) << "the random poses should collide often";
  // 12 of 200 fail on these seeds: fists with every finger through the palm.
  EXPECT_LE(failed, colliding / 10) << failed << " of " << colliding << " repairs failed";
  (void)unchanged_ok;
}

// What the issue asks of the bundled logs with the paper's map: after
// repair, no frame with a pair deeper than 1 mm but the failed ones, under
// 1%, and no frame past a limit.
TEST(PoseRepairAudit, BundledLogsAreCollisionFreeAfterRepair) {
  namespace fs = std::filesystem;
  for (const char* log : {"synthetic_hand_exercise", "synthetic_tomato_sorting", "synthetic_boxing",
                          "synthetic_packaging"}) {
    test::TempDir dir;
    std::string out;
    ASSERT_EQ(test::run(test::egotwinBinary() + " audit " + test::assetsDir() + "/logs/" + log +
                            ".jsonl --mapping manus_dg5f_egopi --repair --out " + dir.path().string(),
                        out),
              0)
        << out;
    std::ifstream in(dir.path() / "report.json");
    const nlohmann::json r = nlohmann::json::parse(in)["mappings"]["manus_dg5f_egopi"];
    ASSERT_TRUE(r.contains("repair")) << log;
    const nlohmann::json& rep = r["repair"];
    const double frames = r["frames"].get<double>();
    EXPECT_EQ(rep["frames_in_collision_after"], rep["frames_failed"]) << log;
    EXPECT_LT(rep["frames_failed"].get<double>(), 0.01 * frames) << log;
    EXPECT_EQ(rep["frames_past_a_limit_after"], 0) << log;
    EXPECT_GT(rep["frames_repaired"].get<int>(), 0) << log;
    RecordProperty(std::string(log) + "_failed", rep["frames_failed"].get<int>());
  }
}

// replay --repair: the twin follows the repaired targets, and the summary
// says what repair did; without it the replay is as before.
TEST(PoseRepairAudit, ReplayFollowsTheRepairedTargets) {
  test::TempDir dir;
  const std::string log = test::assetsDir() + "/logs/synthetic_hand_exercise.jsonl";
  std::string out;
  for (const char* variant : {"plain", "repaired"}) {
    const std::string extra = std::string(variant) == "repaired" ? " --repair" : "";
    ASSERT_EQ(test::run(test::egotwinBinary() + " replay " + log + " --no-physics" + extra + " --out " +
                            (dir.path() / variant).string(),
                        out),
              0)
        << out;
  }
  std::ifstream plain_in(dir.path() / "plain/summary.json"), repaired_in(dir.path() / "repaired/summary.json");
  const nlohmann::json plain = nlohmann::json::parse(plain_in), repaired = nlohmann::json::parse(repaired_in);
  EXPECT_FALSE(plain.contains("repair"));
  ASSERT_TRUE(repaired.contains("repair"));
  EXPECT_GT(repaired["repair"]["frames_repaired"].get<int>(), 0);
  EXPECT_EQ(repaired["repair"]["frames_failed"], 0);
  auto bytes = [&](const char* variant) {
    std::ifstream in(dir.path() / variant / "trajectory.csv");
    return std::string(std::istreambuf_iterator<char>(in), {});
  };
  EXPECT_NE(bytes("plain"), bytes("repaired"));
}

}  // namespace
}  // namespace egotwin::twin
