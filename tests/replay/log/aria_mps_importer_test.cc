// The Aria MPS importer on files written here in MPS's layout
// (mps/hand_tracking/hand_tracking_results.csv, mps/slam/
// closed_loop_trajectory.csv) from a synthetic take: landmark order, the
// device-to-headset turn, confidences, the trajectory found beside it, bad
// files; and a replay whose arms follow the wrists.
#include <gtest/gtest.h>
#include <nlohmann/json.hpp>

#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <functional>
#include <string>

#include "replay/log/importers.h"
#include "replay/log/log_io.h"
#include "replay/log/synthetic_operator.h"
#include "tests/support/temp_dir.h"
#include "tests/support/log_test_support.h"
#include "tests/support/test_support.h"

namespace egotwin::replay {
namespace {

using test::anyContains;
using test::contains;
using test::logError;
std::string egotwin(const std::string& args) { return test::egotwinCommand(args); }

namespace fs = std::filesystem;
using twin::HandSide;

// MPS landmark index -> HaMeR index (MPS: fingertips 0-4, wrist 5, thumb
// intermediate and distal 6-7, per finger proximal, intermediate, distal,
// palm centre 20: Project Aria's MPS hand tracking documentation).
constexpr int kHamerOf[21] = {4, 8, 12, 16, 20, 0, 2, 3, 5, 6, 7, 9, 10, 11, 13, 14, 15, 17, 18, 19, -1};

std::string header() {
  std::string h = "tracking_timestamp_us,left_tracking_confidence";
  for (const char* s : {"left", "right"}) {
    if (std::string(s) == "right") h += ",right_tracking_confidence";
    for (int k = 0; k < 21; ++k)
      for (const char* a : {"tx", "ty", "tz"}) h += std::string(",") + a + "_" + s + "_landmark_" + std::to_string(k) + "_device";
  }
  for (const char* s : {"left", "right"})
    for (const char* f : {"tx", "ty", "tz", "qx", "qy", "qz", "qw"}) h += std::string(",") + f + "_" + s + "_device_wrist";
  return h + "\n";
}

// The device frame of the importer's assumption: OpenXR's view axes turned
// half a turn about x (camera axes).
Eigen::Vector3d deviceFromHeadset(const Eigen::Vector3d& p) { return Eigen::Vector3d(p.x(), -p.y(), -p.z()); }

struct MpsTake {
  TeleopLog synth;
  std::string hands;  // mps/hand_tracking/hand_tracking_results.csv
};

// A synthetic take's keypoints and head pose, written as MPS writes them,
// t0 = 37 709 493 155 us; `confidence(i, side)` per row.
MpsTake writeTake(const test::TempDir& dir, double seconds, const std::function<double(std::size_t, int)>& confidence) {
  SynthOptions so;
  so.keypoints = true;
  so.duration_s = seconds;
  so.dropout_rate = 0;
  so.jitter_s = 0;
  MpsTake take{synthesizeLog(so), ""};
  const auto& kl = take.synth.keypointsOf(HandSide::kLeft);
  const auto& kr = take.synth.keypointsOf(HandSide::kRight);
  std::string csv = header();
  char buf[64];
  for (std::size_t i = 0; i < kr.size(); ++i) {
    csv += std::to_string(37709493155LL + std::llround(kr[i].t * 1e6));
    int s = 0;
    for (const auto* k : {&kl, &kr}) {
      const double c = confidence(i, s++);
      std::snprintf(buf, sizeof buf, ",%.6f", c);
      csv += buf;
      for (int m = 0; m < 21; ++m) {
        // The palm centre (20): between the wrist and the middle knuckle.
        const Eigen::Vector3d p_H = kHamerOf[m] >= 0 ? (*k)[i].points[kHamerOf[m]]
                                                     : 0.5 * ((*k)[i].points[0] + (*k)[i].points[9]);
        const Eigen::Vector3d p = c < 0 ? Eigen::Vector3d::Zero() : deviceFromHeadset(p_H);
        for (int a = 0; a < 3; ++a) {
          std::snprintf(buf, sizeof buf, ",%.9f", p[a]);
          csv += buf;
        }
      }
    }
    for (int w = 0; w < 2; ++w) csv += ",0,0,0,0,0,0,1";
    csv += "\n";
  }
  take.hands = dir.write("mps/hand_tracking/hand_tracking_results.csv", csv);
  std::string traj = "graph_uid,tracking_timestamp_us,utc_timestamp_ns,tx_world_device,ty_world_device,tz_world_device,"
                     "qx_world_device,qy_world_device,qz_world_device,qw_world_device,quality_score\n";
  for (const PoseSample& h : take.synth.headset) {
    const Eigen::Quaterniond q_WD(h.q.toRotationMatrix() * Eigen::Vector3d(1, -1, -1).asDiagonal());
    char row[300];
    std::snprintf(row, sizeof row, "g0,%lld,-1,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,1\n",
                  37709493155LL + std::llround(h.t * 1e6), h.p.x(), h.p.y(), h.p.z(), q_WD.x(), q_WD.y(), q_WD.z(),
                  q_WD.w());
    traj += row;
  }
  dir.write("mps/slam/closed_loop_trajectory.csv", traj);
  return take;
}

TEST(ImportAriaMps, LandmarksIntoHaMeROrderInTheHeadsetFrame) {
  test::TempDir dir;
  // Right hand unseen (-1) in row 3, left below the threshold in row 5.
  const MpsTake take = writeTake(dir, 0.2, [](std::size_t i, int s) {
    if (i == 3 && s == 1) return -1.0;
    return i == 5 && s == 0 ? 0.3 : 0.98;
  });
  LogReadReport report;
  const TeleopLog log = importLog(take.hands, ImportFormat::kAriaMps, {}, &report);
  EXPECT_EQ(log.meta.source, "aria-mps");
  EXPECT_EQ(log.meta.keypoint_frame, "headset");
  const auto& kr = take.synth.keypointsOf(HandSide::kRight);
  ASSERT_EQ(log.keypointsOf(HandSide::kRight).size(), kr.size() - 1);
  ASSERT_EQ(log.keypointsOf(HandSide::kLeft).size(), kr.size() - 1);
  const KeypointSample& k = log.keypointsOf(HandSide::kRight)[0];
  for (int h = 0; h < 21; ++h)
    if (h != 1) EXPECT_LT((k.points[h] - kr[0].points[h]).norm(), 1e-8) << h;
  // The thumb CMC MPS lacks: on the wrist-to-thumb-MCP line.
  EXPECT_LT((k.points[1] - (k.points[0] + 0.25 * (k.points[2] - k.points[0]))).norm(), 1e-12);
  EXPECT_NEAR(k.confidence, 0.98, 1e-9);
  EXPECT_NEAR(log.keypointsOf(HandSide::kRight)[3].t, kr[4].t, 1e-6);  // row 3 skipped
  EXPECT_EQ(log.controllerOf(HandSide::kRight).size(), log.keypointsOf(HandSide::kRight).size());
  // The head from the trajectory found in ../slam, back in OpenXR view axes.
  ASSERT_EQ(log.headset.size(), take.synth.headset.size());
  EXPECT_LT((log.headset[2].p - take.synth.headset[2].p).norm(), 1e-8);
  EXPECT_LT(log.headset[2].q.angularDistance(take.synth.headset[2].q), 1e-6);
  EXPECT_EQ(log.meta.extra.at("time_offset_us"), "37709493155");
  bool unseen = false, low = false;
  for (const auto& w : report.warnings) {
    unseen = unseen || contains(w, "right hand: not tracked in 1 of");
    low = low || contains(w, "left hand: 1 row(s) below min_confidence 0.5");
  }
  EXPECT_TRUE(unseen && low) << ::testing::PrintToString(report.warnings);
  EXPECT_TRUE(contains(log.meta.extra.at("assumed.frames"), "MPS device frame"));
  EXPECT_EQ(statedAssumptions(log.meta).size(), 6u);
}

TEST(ImportAriaMps, ClearErrorsAndAMissingTrajectory) {
  test::TempDir dir;
  const std::string palm = dir.write("wrist_and_palm_poses.csv",
                                     "tracking_timestamp_us,left_tracking_confidence,tx_left_wrist_device\n1,0.9,0.1\n");
  EXPECT_TRUE(contains(logError([&] { importLog(palm, ImportFormat::kAriaMps); }), "wrist_and_palm_poses.csv"));
  const std::string other = dir.write("other.csv", "a,b\n1,2\n");
  EXPECT_TRUE(contains(logError([&] { importLog(other, ImportFormat::kAriaMps); }), "no tracking_timestamp_us"));
  const std::string empty = dir.write("empty.csv", "");
  EXPECT_TRUE(contains(logError([&] { importLog(empty, ImportFormat::kAriaMps); }), "empty.csv: the file is empty"));
  const std::string only_header = dir.write("h/hand_tracking_results.csv", header());
  EXPECT_TRUE(contains(logError([&] { importLog(only_header, ImportFormat::kAriaMps); }), "no data rows"));
  // Garbage in a landmark, a truncated row: errors with their line.
  const MpsTake take = writeTake(dir, 0.1, [](std::size_t, int) { return 0.9; });
  std::ifstream in(take.hands);
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  const std::size_t row3 = text.find('\n', text.find('\n') + 1) + 1;  // line 3's start
  std::string garbage = text;
  garbage.replace(garbage.find(",0.9", row3) + 5, 3, "abc");
  const std::string g = dir.write("g/hand_tracking_results.csv", garbage);
  EXPECT_TRUE(contains(logError([&] { importLog(g, ImportFormat::kAriaMps); }), "hand_tracking_results.csv:3: column"));
  const std::string cut = dir.write("c/hand_tracking_results.csv", text.substr(0, row3 + 200));
  EXPECT_TRUE(contains(logError([&] { importLog(cut, ImportFormat::kAriaMps); }), ":3: short row"));
  // Without a trajectory: a warning, no headset; a named one that is absent: an error.
  fs::copy_file(take.hands, dir.path() / "alone.csv");
  LogReadReport report;
  const TeleopLog log = importLog((dir.path() / "alone.csv").string(), ImportFormat::kAriaMps, {}, &report);
  EXPECT_TRUE(log.headset.empty());
  ASSERT_FALSE(report.warnings.empty());
  EXPECT_TRUE(contains(report.warnings.back(), "no MPS closed-loop trajectory found"));
  ImportOptions o;
  o.trajectory = (dir.path() / "nope.csv").string();
  EXPECT_TRUE(contains(logError([&] { importLog(take.hands, ImportFormat::kAriaMps, o); }), "no such file (--trajectory)"));
  o.trajectory = other;
  EXPECT_TRUE(contains(logError([&] { importLog(take.hands, ImportFormat::kAriaMps, o); }),
                       "not an MPS closed-loop trajectory: missing column(s) tracking_timestamp_us"));
}

TEST(ImportAriaMps, AReplayFollowsBothWrists) {
  test::TempDir dir;
  const MpsTake take = writeTake(dir, 3, [](std::size_t, int) { return 0.95; });
  const std::string native = (dir.path() / "aria.jsonl").string();
  std::string out;
  ASSERT_EQ(test::run(egotwin("import " + take.hands + " --out " + native), out), 0) << out;  // found by its header
  EXPECT_TRUE(contains(out, "assumed controller: the grip rebuilt")) << out;
  ASSERT_EQ(test::run(egotwin("inspect-log " + take.hands + " --from aria-mps"), out), 0) << out;
  EXPECT_TRUE(contains(out, "aria-mps")) << out;
  auto s = test::replayAndAudit(native, dir.path());
  ASSERT_TRUE(s.is_object());
  for (const char* side : {"left", "right"}) {
    EXPECT_GT(s["sides"][side]["arm_frames"].get<int>(), 250) << side;
    EXPECT_GE(s["sides"][side]["ik_success"].get<double>(), 0.9) << side;
  }
}

}  // namespace
}  // namespace egotwin::replay
