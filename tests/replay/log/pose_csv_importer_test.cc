// The pose CSV importer: the change of basis of each convention on known
// poses, the column map by name and by index, time units, a truncated last
// line, garbage; and a replay of a synthetic take written as a Unity app
// would write it, whose arms follow the controllers.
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

const char* kHeader =
    "t,headset_x,headset_y,headset_z,headset_qx,headset_qy,headset_qz,headset_qw,"
    "right_x,right_y,right_z,right_qx,right_qy,right_qz,right_qw\n";

Eigen::Vector3d forwardOf(const PoseSample& p) { return p.q * Eigen::Vector3d(0, 0, -1); }  // OpenXR: -z forward

// Unity: a head 0.5 m forward of the origin at eye height, turned 90 deg
// about y (left-handed: +z forward turns to +x, to the right); the right
// controller 0.3 m in front of it. In OpenXR the head faces +x, stands at
// z = -0.5, and the controller is 0.3 m along the head's -z.
TEST(ImportPoseCsv, UnityPosesTurnIntoOpenXrAxes) {
  test::TempDir dir;
  const double s = std::sqrt(0.5);
  const std::string path = dir.write(
      "unity.csv", std::string(kHeader) + "0,0,1.6,0.5,0," + std::to_string(s) + ",0," + std::to_string(s) +
                       ",0.3,1.6,0.5,0," + std::to_string(s) + ",0," + std::to_string(s) + "\n");
  ImportOptions o;
  o.convention = "unity";
  const TeleopLog log = importLog(path, ImportFormat::kPoseCsv, o);
  EXPECT_EQ(log.meta.xr_convention, "openxr");
  ASSERT_EQ(log.headset.size(), 1u);
  EXPECT_TRUE(log.headset[0].p.isApprox(Eigen::Vector3d(0, 1.6, -0.5), 1e-9)) << log.headset[0].p.transpose();
  EXPECT_TRUE(forwardOf(log.headset[0]).isApprox(Eigen::Vector3d(1, 0, 0), 1e-6)) << forwardOf(log.headset[0]).transpose();
  EXPECT_NEAR((log.headset[0].q * Eigen::Vector3d::UnitY()).y(), 1, 1e-6);  // still upright
  ASSERT_EQ(log.controllerOf(HandSide::kRight).size(), 1u);
  const PoseSample& c = log.controllerOf(HandSide::kRight)[0];
  EXPECT_TRUE(c.p.isApprox(Eigen::Vector3d(0, 0, -0.3), 1e-6)) << c.p.transpose();
  EXPECT_NEAR(c.q.angularDistance(Eigen::Quaterniond::Identity()), 0, 1e-6);
  EXPECT_TRUE(contains(log.meta.extra.at("assumed.conventions"), "Unity (left-handed"));
}

// ROS (REP 103): a head at (1, 0, 1.5) yawed 90 deg about z faces +y (its
// left); in OpenXR it stands at (0, 1.5, -1) and faces -x.
TEST(ImportPoseCsv, RosPosesTurnIntoOpenXrAxes) {
  test::TempDir dir;
  const double s = std::sqrt(0.5);
  const std::string path =
      dir.write("ros.csv", "time,headset_x,headset_y,headset_z,headset_qx,headset_qy,headset_qz,headset_qw\n"
                           "0,1,0,1.5,0,0," + std::to_string(s) + "," + std::to_string(s) + "\n");
  ImportOptions o;
  o.convention = "ros";
  const TeleopLog log = importLog(path, ImportFormat::kPoseCsv, o);
  ASSERT_EQ(log.headset.size(), 1u);
  EXPECT_TRUE(log.headset[0].p.isApprox(Eigen::Vector3d(0, 1.5, -1), 1e-9)) << log.headset[0].p.transpose();
  EXPECT_TRUE(forwardOf(log.headset[0]).isApprox(Eigen::Vector3d(-1, 0, 0), 1e-6)) << forwardOf(log.headset[0]).transpose();
  EXPECT_NEAR((log.headset[0].q * Eigen::Vector3d::UnitY()).y(), 1, 1e-6);
}

// No header: columns by index, .NET ticks, a truncated last line dropped
// with a warning, an untracked row counted.
TEST(ImportPoseCsv, HeaderlessByIndexInTicksWithATruncatedLastLine) {
  test::TempDir dir;
  const std::string path = dir.write("ticks.csv",
                                     "637000000000000000;9;0;1.6;0;0;0;0;1;0.2;1.3;-0.4;0;0;0;1\n"
                                     "637000000000111111;9;0;1.6;0;0;0;0;1;;;;;;;\n"
                                     "637000000000222222;9;0;1.6;0;0;0;0;1;0.2;1.3;-0.4;0;0;0;1\n"
                                     "637000000000333333;9;0;1.6;0;0;0;0;1;0.2;1.3;-0");
  ImportOptions o;
  o.time_units = "ticks";
  o.columns = "t=0;headset=2,3,4,5,6,7,8;left=9,10,11,12,13,14,15";
  LogReadReport report;
  const TeleopLog log = importLog(path, ImportFormat::kPoseCsv, o, &report);
  ASSERT_EQ(log.headset.size(), 3u);
  EXPECT_NEAR(log.headset[1].t, 0.0111111, 1e-9);
  EXPECT_NEAR(log.headset[2].t, 0.0222222, 1e-9);
  ASSERT_EQ(log.controllerOf(HandSide::kLeft).size(), 2u);
  EXPECT_TRUE(log.controllerOf(HandSide::kLeft)[0].p.isApprox(Eigen::Vector3d(0.2, -0.3, -0.4), 1e-9));
  bool truncated = false, untracked = false;
  for (const auto& w : report.warnings) {
    truncated = truncated || contains(w, "ticks.csv:4: the last line is truncated");
    untracked = untracked || contains(w, "left: 1 of 3 rows without a pose");
  }
  EXPECT_TRUE(truncated && untracked) << ::testing::PrintToString(report.warnings);
  // The same short row before the end is an error with its line.
  const std::string mid = dir.write("mid.csv", "0;9;0;1.6;0;0;0;0;1\n1;9;0;1.6\n2;9;0;1.6;0;0;0;0;1\n");
  o.columns = "t=0;headset=2,3,4,5,6,7,8";
  EXPECT_TRUE(contains(logError([&] { importLog(mid, ImportFormat::kPoseCsv, o); }), "mid.csv:2: 4 fields"));
}

TEST(ImportPoseCsv, ColumnsByNameAndClearErrors) {
  test::TempDir dir;
  const std::string path = dir.write("named.csv",
                                     "ms,hx,hy,hz,hqx,hqy,hqz,hqw\n0,0,1.6,0,0,0,0,1\n10,0,1.6,0,0,0,0,1\n");
  ImportOptions o;
  o.columns = "t=ms;headset=hx,hy,hz,hqx,hqy,hqz,hqw";
  o.time_units = "ms";
  const TeleopLog log = importLog(path, ImportFormat::kPoseCsv, o);
  ASSERT_EQ(log.headset.size(), 2u);
  EXPECT_DOUBLE_EQ(log.headset[1].t, 0.01);
  EXPECT_EQ(log.meta.extra.at("rate_hz"), "100");
  o.columns = "t=ms;headset=hx,hy,hz,hqx,hqy,hqz";
  EXPECT_THROW(importLog(path, ImportFormat::kPoseCsv, o), std::invalid_argument);
  o.columns = "t=ms;headset=hx,hy,hz,qx,hqy,hqz,hqw";
  EXPECT_TRUE(contains(logError([&] { importLog(path, ImportFormat::kPoseCsv, o); }), "no column named 'qx'"));
  o.columns = "t=0;headset=hx,1,2,3,4,5,6";
  EXPECT_THROW(importLog(path, ImportFormat::kPoseCsv, o), std::invalid_argument);
  o.columns.clear();
  EXPECT_TRUE(contains(logError([&] { importLog(path, ImportFormat::kPoseCsv, o); }), "no time column"));
  EXPECT_TRUE(contains(logError([&] { importLog(dir.write("empty.csv", ""), ImportFormat::kPoseCsv, o); }), "empty"));
  const std::string garbage = dir.write("garbage.csv", std::string(kHeader) + "0,0,1.6,0,0,0,0,1,0,0,0,0,0,0,1\n"
                                                                               "1,zero,1.6,0,0,0,0,1,0,0,0,0,0,0,1\n"
                                                                               "2,0,1.6,0,0,0,0,1,0,0,0,0,0,0,1\n");
  EXPECT_TRUE(contains(logError([&] { importLog(garbage, ImportFormat::kPoseCsv, o); }),
                       "garbage.csv:3: headset x 'headset_x' 'zero' is not a number"));
  const std::string norm = dir.write("norm.csv", std::string(kHeader) + "0,0,1.6,0,0,0,0,2,0,0,0,0,0,0,1\n");
  EXPECT_TRUE(contains(logError([&] { importLog(norm, ImportFormat::kPoseCsv, o); }), "quaternion has norm 2"));
  const std::string back = dir.write("back.csv", std::string(kHeader) + "1,0,1.6,0,0,0,0,1,0,0,0,0,0,0,1\n"
                                                                         "0,0,1.6,0,0,0,0,1,0,0,0,0,0,0,1\n");
  EXPECT_TRUE(contains(logError([&] { importLog(back, ImportFormat::kPoseCsv, o); }), "back.csv:3: time goes backwards"));
}

// A synthetic take written as a Unity app logs it (every device in the
// world, left-handed, ms), imported, replayed and audited: both arms follow.
TEST(ImportPoseCsv, AUnityTakeReplaysWithTheArmsFollowing) {
  SynthOptions so;
  so.duration_s = 3;
  so.dropout_rate = 0;
  so.jitter_s = 0;
  const TeleopLog synth = synthesizeLog(so);
  ASSERT_EQ(synth.headset.size(), synth.controllerOf(HandSide::kRight).size());
  ASSERT_EQ(synth.headset.size(), synth.controllerOf(HandSide::kLeft).size());
  const auto unity = [](const Eigen::Isometry3d& X, std::string& row) {
    const Eigen::Quaterniond q(X.linear());
    char buf[200];
    // OpenXR -> Unity: z mirrored, so (x, y, -z) and (-qx, -qy, qz, qw).
    std::snprintf(buf, sizeof buf, ",%.9f,%.9f,%.9f,%.9f,%.9f,%.9f,%.9f", X.translation().x(), X.translation().y(),
                  -X.translation().z(), -q.x(), -q.y(), q.z(), q.w());
    row += buf;
  };
  const auto iso = [](const PoseSample& p) {
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() = p.q.toRotationMatrix();
    X.translation() = p.p;
    return X;
  };
  std::string csv = "time_ms,hx,hy,hz,hqx,hqy,hqz,hqw,lx,ly,lz,lqx,lqy,lqz,lqw,rx,ry,rz,rqx,rqy,rqz,rqw\n";
  for (std::size_t i = 0; i < synth.headset.size(); ++i) {
    std::string row = std::to_string(1000.0 * synth.headset[i].t + 5000);
    const Eigen::Isometry3d X_WH = iso(synth.headset[i]);
    unity(X_WH, row);
    unity(X_WH * iso(synth.controllerOf(HandSide::kLeft)[i]), row);
    unity(X_WH * iso(synth.controllerOf(HandSide::kRight)[i]), row);
    csv += row + "\n";
  }
  test::TempDir dir;
  const std::string path = dir.write("quest_take.csv", csv);
  const std::string native = (dir.path() / "take.jsonl").string();
  std::string out;
  const std::string flags = " --from pose-csv --convention unity --time-units ms --columns "
                            "'t=time_ms;headset=hx,hy,hz,hqx,hqy,hqz,hqw;left=lx,ly,lz,lqx,lqy,lqz,lqw;"
                            "right=rx,ry,rz,rqx,rqy,rqz,rqw'";
  ASSERT_EQ(test::run(egotwin("import " + path + flags + " --out " + native), out), 0) << out;
  EXPECT_TRUE(contains(out, "assumed conventions: poses in Unity")) << out;
  const TeleopLog log = readLog(native);
  ASSERT_EQ(log.controllerOf(HandSide::kRight).size(), synth.controllerOf(HandSide::kRight).size());
  for (std::size_t i = 0; i < log.headset.size(); i += 37) {
    EXPECT_NEAR((log.controllerOf(HandSide::kRight)[i].p - synth.controllerOf(HandSide::kRight)[i].p).norm(), 0, 1e-6);
    EXPECT_NEAR(log.controllerOf(HandSide::kLeft)[i].q.angularDistance(synth.controllerOf(HandSide::kLeft)[i].q), 0, 1e-6);
    EXPECT_NEAR((log.headset[i].p - synth.headset[i].p).norm(), 0, 1e-6);
  }
  ASSERT_EQ(test::run(egotwin("inspect-log " + path + flags), out), 0) << out;
  auto s = test::replayAndAudit(native, dir.path());
  ASSERT_TRUE(s.is_object());
  for (const char* side : {"left", "right"}) {
    EXPECT_GT(s["sides"][side]["arm_frames"].get<int>(), 250) << side;
    EXPECT_GE(s["sides"][side]["ik_success"].get<double>(), 0.9) << side;
  }
}

}  // namespace
}  // namespace egotwin::replay
