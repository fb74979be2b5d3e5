// Operator calibration (retarget/operator_calibration.h, replay/log/
// calibration_poses.h): a synthetic operator's injected glove bias comes
// back from the calibration segment of its log, through the paper's map,
// on both hands; the overlay file round-trips and its errors name the
// field; `egotwin calibrate` writes what `--calibration-overlay` reads.
#include "replay/log/calibration_poses.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <fstream>
#include <memory>
#include <string>

#include "replay/commands/commands.h"
#include "replay/log/assets.h"
#include "replay/log/log_io.h"
#include "replay/log/synthetic_operator.h"
#include "retarget/hand_map.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace egotwin::replay {
namespace {

std::shared_ptr<retarget::HandMap> paperMap(twin::HandSide side) {
  const auto model = test::preset("r1pro_tesollo");
  const std::string maps = findAssetsDir() + "/maps";
  return std::make_shared<retarget::HandMap>(
      retarget::loadHandMap(retarget::resolveHandMap("manus_dg5f_egopi", maps)), model, side);
}

// A task log that starts with the calibration segment.
SynthOptions biasedOperator(unsigned seed) {
  SynthOptions o;
  o.scenario = SynthScenario::kTomatoSorting;
  o.calibration_segment = true;
  o.seed = seed;
  o.bias_gain = 0.1;        // gains 0.9 to 1.1
  o.bias_offset_deg = 6.0;  // offsets -6 to 6 deg
  return o;
}

// The figure: offsets within 1 deg, gains within 2 %, both hands;
// over 30 operators (seeds), the worst of each recorded.
TEST(OperatorCalibration, RecoversASyntheticOperatorsBias) {
  double worst_offset = 0, worst_gain = 0;
  for (unsigned seed = 1; seed <= 30; ++seed) {
    const SynthOptions o = biasedOperator(seed);
    const TeleopLog log = synthesizeLog(o);
    const auto truth = operatorBias(o);
    const auto segments = calibrationSegments(log, {});
    ASSERT_EQ(segments.size(), 14u) << "each calibration pose twice, the task's labels not taken";
    for (twin::HandSide side : {twin::HandSide::kLeft, twin::HandSide::kRight}) {
      const int s = TeleopLog::index(side);
      const auto poses = calibrationPosesOf(log, side, segments);
      ASSERT_EQ(poses.size(), 14u);
      const retarget::CalibrationFit fit = retarget::fitGloveBias(*paperMap(side), poses);
      for (int i = 0; i < 20; ++i) {
        worst_offset = std::max(worst_offset, std::abs(fit.bias.offset[i] - truth[s].offset[i]));
        EXPECT_NEAR(fit.bias.offset[i], truth[s].offset[i], 1.0) << "seed " << seed << " side " << s << " value " << i;
        if (!fit.gain_identified[i]) continue;
        worst_gain = std::max(worst_gain, std::abs(fit.bias.gain[i] / truth[s].gain[i] - 1));
        EXPECT_NEAR(fit.bias.gain[i] / truth[s].gain[i], 1.0, 0.02) << "seed " << seed << " side " << s << " value " << i;
      }
      // The middle finger's spread is 0 in every pose (spread is measured from it): its gain is not told.
      for (int i = 0; i < 20; ++i) EXPECT_EQ(fit.gain_identified[i], i != 8) << i;
      EXPECT_LT(fit.rms_target_rad, 0.25 * fit.rms_target_rad_before) << "the fit moves the targets to the poses'";
    }
  }
  RecordProperty("worst_offset_deg", std::to_string(worst_offset));
  RecordProperty("worst_gain", std::to_string(worst_gain));
  std::printf("30 operators, both hands: worst offset %.3f deg, worst identified gain %.2f %%\n", worst_offset,
              100 * worst_gain);
}

// The hand exercise's single short holds calibrate too, less tightly: its
// spread pose is held 0.7 s once, and a finger's spread gain rests on it.
TEST(OperatorCalibration, TheHandExerciseCalibratesLessTightly) {
  SynthOptions o;
  o.scenario = SynthScenario::kHandExercise;
  o.seed = 1;
  o.bias_gain = 0.1;
  o.bias_offset_deg = 6.0;
  const TeleopLog log = synthesizeLog(o);
  const auto truth = operatorBias(o);
  const auto poses = calibrationPosesOf(log, twin::HandSide::kLeft, calibrationSegments(log, {}));
  ASSERT_EQ(poses.size(), 9u) << "the open hand three times";
  const retarget::CalibrationFit fit = retarget::fitGloveBias(*paperMap(twin::HandSide::kLeft), poses);
  for (int i = 0; i < 20; ++i) {
    EXPECT_NEAR(fit.bias.offset[i], truth[0].offset[i], 1.0) << i;
    if (fit.gain_identified[i]) EXPECT_NEAR(fit.bias.gain[i] / truth[0].gain[i], 1.0, 0.05) << i;
  }
}

// An unbiased operator is left (nearly) as they are, and correcting by the
// truth undoes the bias exactly.
TEST(OperatorCalibration, AnUnbiasedOperatorKeepsTheIdentity) {
  SynthOptions o;
  o.scenario = SynthScenario::kHandExercise;
  const TeleopLog log = synthesizeLog(o);
  const auto poses = calibrationPosesOf(log, twin::HandSide::kRight, calibrationSegments(log, {}));
  const retarget::CalibrationFit fit = retarget::fitGloveBias(*paperMap(twin::HandSide::kRight), poses);
  for (int i = 0; i < 20; ++i) {
    EXPECT_NEAR(fit.bias.gain[i], 1.0, 0.02) << i;
    EXPECT_NEAR(fit.bias.offset[i], 0.0, 1.0) << i;
  }
  // Already calibrated: fitting the corrected readings again gives the identity.
  std::vector<retarget::CalibrationPose> calibrated = poses;
  for (auto& p : calibrated) p.measured = fit.bias.correct(p.measured);
  const retarget::CalibrationFit again = retarget::fitGloveBias(*paperMap(twin::HandSide::kRight), calibrated);
  for (int i = 0; i < 20; ++i) {
    EXPECT_NEAR(again.bias.gain[i], 1.0, 1e-4) << i;
    EXPECT_NEAR(again.bias.offset[i], 0.0, 1e-3) << i;
  }
  const SynthOptions biased = biasedOperator(3);
  const auto truth = operatorBias(biased);
  retarget::GloveValues reading{};
  for (int i = 0; i < 20; ++i) reading[i] = truth[1].gain[i] * (10.0 + i) + truth[1].offset[i];
  const auto corrected = truth[1].correct(reading);
  for (int i = 0; i < 20; ++i) EXPECT_NEAR(corrected[i], 10.0 + i, 1e-12);
}

TEST(OperatorCalibration, SegmentsByLabelOrByTime) {
  TeleopLog log;
  log.subtasks = {{0, 1, "open hand"}, {1, 2, "reach"}, {2, 3, "calibrate: fist"}};
  const auto found = calibrationSegments(log, {});
  ASSERT_EQ(found.size(), 2u);
  EXPECT_EQ(found[0].pose, "open hand");
  EXPECT_EQ(found[1].pose, "fist");
  const PoseSegment given = parsePoseSegment("pinch thumb to ring=3.5:4.25");
  EXPECT_EQ(given.pose, "pinch thumb to ring");
  EXPECT_DOUBLE_EQ(given.start, 3.5);
  EXPECT_DOUBLE_EQ(given.end, 4.25);
  EXPECT_EQ(calibrationSegments(log, {given}).size(), 1u);
  for (const char* bad : {"fist", "fist=1", "fist=2:1", "fist=a:2", "wave=1:2"})
    EXPECT_THROW(parsePoseSegment(bad), std::invalid_argument) << bad;
}

TEST(OperatorCalibration, OverlayRoundTripsAndNamesBadFields) {
  test::TempDir dir;
  retarget::OperatorCalibration c;
  c.hand_map = "manus_dg5f_egopi";
  retarget::GloveBias b;
  for (int i = 0; i < 20; ++i) b.gain[i] = 1 + 0.01 * i, b.offset[i] = -3.25 + 0.5 * i;
  c.hands[1] = b;
  const std::string path = (dir.path() / "cal.yaml").string();
  std::ofstream(path) << retarget::operatorCalibrationYaml(c, "a test");
  const auto back = retarget::loadOperatorCalibration(path);
  EXPECT_EQ(back.hand_map, "manus_dg5f_egopi");
  EXPECT_FALSE(back.hands[0]);
  ASSERT_TRUE(back.hands[1]);
  for (int i = 0; i < 20; ++i) {
    EXPECT_DOUBLE_EQ(back.hands[1]->gain[i], b.gain[i]);
    EXPECT_DOUBLE_EQ(back.hands[1]->offset[i], b.offset[i]);
  }
  std::ofstream(path) << "right:\n  gain: [1, 2]\n  offset: [0, 0]\n";
  EXPECT_NE(test::errorOf([&] { retarget::loadOperatorCalibration(path); }).find("right.gain"), std::string::npos);
  std::string zeros = "left:\n  gain: [";
  for (int i = 0; i < 20; ++i) zeros += std::string(i ? ", " : "") + (i == 4 ? "0" : "1");
  zeros += "]\n  offset: [0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0, 0]\n";
  std::ofstream(path) << zeros;
  EXPECT_NE(test::errorOf([&] { retarget::loadOperatorCalibration(path); }).find("positive gain"), std::string::npos);
}

// The command line: a biased operator's log, calibrated, then read with
// the overlay: the corrected gloves are the unbiased operator's to within
// the fit's error.
// `egotwin synth-log` of a biased operator with a calibration segment into
// DIR/biased.jsonl, then `egotwin calibrate` of it into DIR/cal.yaml;
// returns calibrate's output.
std::string synthesizeAndCalibrate(const test::TempDir& dir, const std::string& scenario, int seed) {
  const std::string biased = (dir.path() / "biased.jsonl").string(), cal = (dir.path() / "cal.yaml").string();
  std::string out;
  EXPECT_EQ(test::run(test::shellQuote(test::egotwinBinary()) + " synth-log --scenario " + scenario + " --seed " +
                          std::to_string(seed) + " --calibration-segment --bias-gain 0.1 --bias-offset-deg 6 --out " +
                          test::shellQuote(biased) + " 2>&1", out), 0)
      << out;
  EXPECT_EQ(test::run(test::shellQuote(test::egotwinBinary()) + " calibrate " + test::shellQuote(biased) +
                          " --out " + test::shellQuote(cal) + " 2>&1", out), 0)
      << out;
  return out;
}

TEST(OperatorCalibration, CalibrateWritesWhatTheOverlayOptionReads) {
  test::TempDir dir;
  const std::string biased = (dir.path() / "biased.jsonl").string(), cal = (dir.path() / "cal.yaml").string();
  const std::string out = synthesizeAndCalibrate(dir, "tomato-sorting", 5);
  ASSERT_FALSE(::testing::Test::HasFailure()) << out;
  EXPECT_NE(out.find("right hand: 14 poses"), std::string::npos) << out;
  EXPECT_NE(out.find("value(s) 8 alike in every pose"), std::string::npos) << out;
  const auto overlay = retarget::loadOperatorCalibration(cal);
  ASSERT_TRUE(overlay.hands[0] && overlay.hands[1]);

  SynthOptions o = biasedOperator(5);
  const auto truth = operatorBias(o);
  for (int s = 0; s < 2; ++s)
    for (int i = 0; i < 20; ++i) {
      EXPECT_NEAR(overlay.hands[s]->offset[i], truth[s].offset[i], 1.0) << s << " " << i;
      if (i != 8) EXPECT_NEAR(overlay.hands[s]->gain[i] / truth[s].gain[i], 1.0, 0.02) << s << " " << i;
    }
  LogSource source;
  source.log = biased;
  source.calibration_overlay = cal;
  const TeleopLog corrected = source.open(nullptr);
  o.bias_gain = o.bias_offset_deg = 0;
  const TeleopLog unbiased = synthesizeLog(o);
  ASSERT_EQ(corrected.glove[1].size(), unbiased.glove[1].size());
  double worst = 0;
  for (std::size_t k = 0; k < corrected.glove[1].size(); ++k)
    for (int i = 0; i < 20; ++i)
      worst = std::max(worst, std::abs(corrected.glove[1][k].values[i] - unbiased.glove[1][k].values[i]));
  EXPECT_LT(worst, 2.5) << "deg: within the fit's error times the largest reading, and the noise's rounding";
}

// A log may name its overlay in its metadata (a file beside it); the option
// wins over it, and a name outside the log's folder is refused.
TEST(OperatorCalibration, TheLogsMetadataCanNameItsOverlay) {
  test::TempDir dir;
  const std::string biased = (dir.path() / "biased.jsonl").string(), cal = (dir.path() / "cal.yaml").string();
  const std::string out = synthesizeAndCalibrate(dir, "hand-exercise", 3);
  ASSERT_FALSE(::testing::Test::HasFailure()) << out;
  LogSource explicit_source;
  explicit_source.log = biased;
  explicit_source.calibration_overlay = cal;
  const TeleopLog by_option = explicit_source.open(nullptr);

  TeleopLog named = readLog(biased);
  named.meta.extra["calibration_overlay"] = "cal.yaml";
  const std::string named_path = (dir.path() / "named.jsonl").string();
  writeLog(named, named_path);
  LogSource by_metadata;
  by_metadata.log = named_path;
  const TeleopLog corrected = by_metadata.open(nullptr);
  ASSERT_EQ(corrected.glove[1].size(), by_option.glove[1].size());
  for (std::size_t k = 0; k < corrected.glove[1].size(); ++k)
    for (int i = 0; i < 20; ++i) ASSERT_EQ(corrected.glove[1][k].values[i], by_option.glove[1][k].values[i]);

  for (const char* outside : {"../cal.yaml", "/etc/passwd"}) {
    named.meta.extra["calibration_overlay"] = outside;
    writeLog(named, named_path);
    const std::string why = test::errorOf([&] { by_metadata.open(nullptr); });
    EXPECT_NE(why.find("must name a file in the log's folder"), std::string::npos) << why;
  }
}

}  // namespace
}  // namespace egotwin::replay
