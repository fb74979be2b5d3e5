#include "retarget/hand_map.h"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <random>

#include <nlohmann/json.hpp>

#include "retarget/manus.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"
#include "twin/errors.h"
#include "twin/kinematics.h"

namespace egotwin::retarget {
namespace {

using twin::HandSide;
constexpr double kDeg = M_PI / 180.0;

std::string mapsDir() { return test::assetsDir() + "/maps"; }

HandMap presetMap(const std::string& name, HandSide side) {
  const HandMapConfig config = loadHandMap(resolveHandMap(name, mapsDir()));
  return HandMap(config, test::preset(config.robot), side);
}

// The published formulas, written out here independently of the YAML, in
// degrees before the per-side signs.
std::array<double, 20> egopiManusDeg(const std::array<double, 20>& q) {
  std::array<double, 20> r{};
  r[0] = (38.5 - q[1]) * 0.7;
  r[1] = (q[0] + 36.0) * 1.2;
  r[2] = (q[2] + 10.0) * 1.2;
  r[3] = (q[3] + 5.0) * 1.2;
  r[4] = q[4];
  r[5] = q[5] * 1.1;
  r[6] = q[6] * 1.1;
  r[7] = q[7];
  for (int i = 8; i < 16; ++i) r[i] = q[i];
  r[16] = (q[17] > 55 && q[18] > 25) ? std::abs(q[16]) * 2.0 : std::abs(q[16]) / 1.5;
  r[17] = q[16];
  r[18] = q[17];
  r[19] = q[19];
  return r;
}

std::array<double, 20> tesolloBaseDeg(const std::array<double, 20>& q) {
  std::array<double, 20> r{};
  r[0] = 58.5 - q[1];
  r[1] = q[0] + 20;
  r[2] = q[2];
  r[3] = 0.5 * (q[2] + q[3]);
  r[4] = q[4];
  r[5] = q[5];
  r[6] = q[6] - 40;
  r[7] = q[7];
  r[8] = q[8];
  r[9] = q[9];
  r[10] = q[10] - 30;
  r[11] = q[11];
  r[12] = q[12];
  r[13] = q[13];
  r[14] = q[14];
  r[15] = q[15];
  r[16] = (q[17] > 55 && q[18] > 25) ? std::abs(q[16]) * 2 : std::abs(q[16]) / 1.5;
  r[17] = q[16];
  r[18] = q[17];
  r[19] = q[18];
  return r;
}

const double kTesolloScale[20] = {1, 1.6, 1.3, 1.3, 1, 1, 1.3, 1.7, 1, 1, 1.3, 1.7, 1, 1, 1.3, 1.7, 1, 1, 1, 1};
const double kSignRight[20] = {1, -1, 1, 1, -1, 1, 1, 1, -1, 1, 1, 1, -1, 1, 1, 1, 1, -1, 1, 1};
const double kSignLeft[20] = {-1, 1, -1, -1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, 1, -1, 1, 1, 1};

// A half-closed hand, curled pinky (both thresholds passed).
const std::array<double, 20> kCurled = {-20, 30, 25, 15,  5, 40, 35, 20,  -3, 45, 40, 20,
                                        -6, 50, 45, 25,  -12, 60, 30, 15};
// The same with the pinky PIP under 25 deg: the other branch of the rule.
std::array<double, 20> straightPinky() {
  auto q = kCurled;
  q[18] = 20;
  return q;
}

TEST(HandMap, EgoPiManusMatchesThePaperBothSidesBothBranches) {
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    const HandMap map = presetMap("manus_dg5f_egopi", side);
    ASSERT_EQ(map.outputs(), 20);
    for (const auto& input : {kCurled, straightPinky()}) {
      HandTargets t = map.initialTargets();
      map.map(input.data(), 20, t);
      ASSERT_TRUE(t.valid) << t.problem;
      const auto expected = egopiManusDeg(input);
      const double* sign = side == HandSide::kLeft ? kSignLeft : kSignRight;
      const auto& model = *test::preset("r1pro_tesollo");
      for (int i = 0; i < 20; ++i) {
        const double want = expected[i] * kDeg * sign[i];
        EXPECT_NEAR(t.unclamped[i], want, 1e-12) << map.jointName(i);
        const int q = map.coordinate(i);
        EXPECT_NEAR(t.q[i], std::clamp(want, model.q_lower[q], model.q_upper[q]), 1e-12) << map.jointName(i);
        EXPECT_EQ(bool(t.clamped[i]), t.q[i] != t.unclamped[i]);
      }
    }
  }
}

TEST(HandMap, LittleFingerRuleByHand) {
  // Right hand, pinky spread -12 deg: curled branch 24 deg, else 8 deg.
  const HandMap map = presetMap("manus_dg5f_egopi", HandSide::kRight);
  HandTargets t = map.initialTargets();
  map.map(kCurled.data(), 20, t);
  EXPECT_NEAR(t.unclamped[16], 24 * kDeg, 1e-12);
  EXPECT_EQ(map.jointName(16), "rj_dg_5_1");
  const auto straight = straightPinky();
  map.map(straight.data(), 20, t);
  EXPECT_NEAR(t.unclamped[16], 8 * kDeg, 1e-12);
  // And the thumb's first joint by hand: (38.5 - 30) * 0.7 = 5.95 deg.
  EXPECT_NEAR(t.unclamped[0], 5.95 * kDeg, 1e-12);
  // Right sign of 1_2 is -1: -(−20 + 36) * 1.2 = -19.2 deg.
  EXPECT_NEAR(t.unclamped[1], -19.2 * kDeg, 1e-12);
}

TEST(HandMap, TesolloMatchesTheirNodeWithBackBendingAndClamping) {
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    const HandMap map = presetMap("manus_dg5f_tesollo", HandSide(side));
    const auto& model = *test::preset("r1pro_tesollo");
    const double* sign = side == HandSide::kLeft ? kSignLeft : kSignRight;
    for (const auto& input : {kCurled, straightPinky()}) {
      HandTargets t = map.initialTargets();
      map.map(input.data(), 20, t);
      ASSERT_TRUE(t.valid);
      const auto base = tesolloBaseDeg(input);
      for (int i = 0; i < 20; ++i) {
        double v = base[i] * kTesolloScale[i] * kDeg * sign[i];
        // No back-bending, the rule as Tesollo states it per hand.
        const bool exempt = i == 4 || i == 8 || i == 12 || i == 16 || i == 17;
        if (!exempt) {
          const bool may_not_be_positive =
              side == HandSide::kRight ? i == 1 : (i == 0 || i == 2 || i == 3);
          if (may_not_be_positive ? v > 0 : v < 0) v = 0;
        }
        EXPECT_NEAR(t.unclamped[i], v, 1e-12) << map.jointName(i);
        const int q = map.coordinate(i);
        EXPECT_NEAR(t.q[i], std::clamp(v, model.q_lower[q], model.q_upper[q]), 1e-12) << map.jointName(i);
      }
    }
  }
}

TEST(HandMap, TesolloBackBendingAndClampingTakeEffect) {
  const HandMap map = presetMap("manus_dg5f_tesollo", HandSide::kRight);
  // Index PIP at 10 deg: (10 - 40) * 1.3 < 0, so zeroed.
  auto q = kCurled;
  q[6] = 10;
  // Thumb CMC stretch -40: 1_1 = 98.5 deg, past the 51-deg stop.
  q[1] = -40;
  // A fist: middle PIP 110 deg -> (110 - 30) * 1.3 = 104 deg, past 90.
  q[10] = 110;
  HandTargets t = map.initialTargets();
  map.map(q.data(), 20, t);
  EXPECT_TRUE(t.back_bend_zeroed[6]);
  EXPECT_EQ(t.unclamped[6], 0.0);
  EXPECT_TRUE(t.clamped[0]);
  EXPECT_NEAR(t.unclamped[0], 98.5 * kDeg, 1e-12);
  EXPECT_NEAR(t.q[0], 0.8901179185171081, 1e-12);  // rj_dg_1_1's upper limit
  EXPECT_TRUE(t.clamped[10]);
  EXPECT_NEAR(t.unclamped[10], 104 * kDeg, 1e-12);
  EXPECT_NEAR(t.q[10], M_PI / 2, 1e-12);
  EXPECT_GE(t.clamped_count, 2);
}

TEST(HandMap, HamerMatchesThePaper) {
  std::mt19937 rng(3);
  std::uniform_real_distribution<double> u(-0.5, 1.2);
  std::array<double, 20> a;
  for (auto& v : a) v = u(rng);
  std::array<double, 20> r;
  for (int i : {0, 1, 2, 3, 5, 8, 9, 13, 15}) r[i] = a[i];
  r[4] = a[4] - 0.12;
  r[6] = (a[6] + 0.18) * 1.1;
  r[7] = (a[7] + 0.18) * 1.1;
  r[10] = (a[10] + 0.18) * 1.1;
  r[11] = (a[11] + 0.18) * 1.1;
  r[12] = a[12] + 0.09;
  r[14] = a[14] * 0.9;
  r[16] = a[16] * -1.1;
  r[17] = a[17] + 0.24;
  r[18] = a[18] * 1.2;
  r[19] = a[19] * 1.3;
  const double mirror[20] = {-1, -1, -1, -1, -1, 1, 1, 1, -1, 1, 1, 1, -1, 1, 1, 1, -1, -1, 1, 1};
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    const HandMap map = presetMap("hamer_dg5f_egopi", side);
    HandTargets t = map.initialTargets();
    map.map(a.data(), 20, t);
    ASSERT_TRUE(t.valid) << t.problem;
    for (int i = 0; i < 20; ++i)
      EXPECT_NEAR(t.unclamped[i], r[i] * (side == HandSide::kLeft ? mirror[i] : 1.0), 1e-12) << i;
  }
}

TEST(HandMap, LeftHamerMirrorsTheRightDg5fLimits) {
  // The left signs must map the right hand's range onto the left's.
  const auto& model = *test::preset("r1pro_tesollo");
  const HandMap left = presetMap("hamer_dg5f_egopi", HandSide::kLeft);
  const HandMap right = presetMap("hamer_dg5f_egopi", HandSide::kRight);
  const HandMapConfig& c = left.config();
  for (int i = 0; i < 20; ++i) {
    const double s = c.outputs[i].sign_left;
    const int l = left.coordinate(i), r = right.coordinate(i);
    const double lo = s > 0 ? model.q_lower[r] : -model.q_upper[r];
    const double hi = s > 0 ? model.q_upper[r] : -model.q_lower[r];
    EXPECT_NEAR(model.q_lower[l], lo, 1e-9) << left.jointName(i);
    EXPECT_NEAR(model.q_upper[l], hi, 1e-9) << left.jointName(i);
  }
}

TEST(HandMap, InspireActuatorsAndMimicFollowers) {
  const auto model = test::preset("r1pro_inspire");
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    const HandMap map = presetMap("manus_inspire", side);
    ASSERT_EQ(map.outputs(), 6);
    auto q = kCurled;
    HandTargets t = map.initialTargets();
    map.map(q.data(), 20, t);
    ASSERT_TRUE(t.valid);
    EXPECT_NEAR(t.q[0], (-20 + 20) * 1.25 * kDeg, 1e-12);           // thumb yaw
    EXPECT_NEAR(t.q[1], 0.2 * (25 + 15) * kDeg, 1e-12);            // thumb pitch
    EXPECT_NEAR(t.q[2], 0.5 * (40 + 35) * kDeg, 1e-12);            // index
    EXPECT_NEAR(t.q[5], 0.5 * (60 + 30) * kDeg, 1e-12);            // pinky
    Eigen::VectorXd robot_q = model->neutralConfiguration();
    map.apply(t, robot_q);
    const std::string p = side == HandSide::kLeft ? "L_" : "R_";
    EXPECT_NEAR(robot_q[model->qIndex(p + "index_intermediate_joint")], t.q[2], 1e-12);
    EXPECT_NEAR(robot_q[model->qIndex(p + "thumb_distal_joint")], 2.4 * t.q[1], 1e-12);
  }
  // A fist clamps the fingers at their 1.7 rad stop.
  const HandMap map = presetMap("manus_inspire", HandSide::kRight);
  std::array<double, 20> fist{};
  for (int f = 1; f < 5; ++f) fist[4 * f + 1] = 95, fist[4 * f + 2] = 110;
  HandTargets t = map.initialTargets();
  map.map(fist.data(), 20, t);
  EXPECT_TRUE(t.clamped[2]);
  EXPECT_NEAR(t.q[2], 1.7, 1e-12);
}

// The same glove values on either hand mean the same motion (the
// convention twin::manusToAnatomical states): through Tesollo's signs, a
// positive index spread moves both DG-5F index tips toward their thumbs, and
// a positive thumb spread both thumbs toward the palm.
TEST(HandMap, TesolloSignsReadBothGlovesAnatomically) {
  const auto model = test::preset("r1pro_tesollo");
  twin::KinematicsData data(*model);
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    const HandMap map = presetMap("manus_dg5f_tesollo", side);
    const std::string p = side == HandSide::kLeft ? "ll_dg_" : "rl_dg_";
    auto tipInPalm = [&](const std::array<double, 20>& glove, const char* tip) {
      HandTargets t = map.initialTargets();
      map.map(glove.data(), 20, t);
      Eigen::VectorXd q = model->neutralConfiguration();
      map.apply(t, q);
      twin::forwardKinematics(*model, q, data);
      return Eigen::Vector3d((data.X_WL[model->linkIndex(p + "palm")].inverse() *
                              data.X_WL[model->linkIndex(p + tip)]).translation());
    };
    std::array<double, 20> base{}, spread{}, abducted{};
    base[0] = -20;  // the thumb spread at the map's zero
    spread = base;
    spread[4] = 15;
    abducted = base;
    abducted[0] = 10;
    const Eigen::Vector3d thumb_side = tipInPalm(base, "1_tip");
    const Eigen::Vector3d index0 = tipInPalm(base, "2_tip"), index1 = tipInPalm(spread, "2_tip");
    EXPECT_GT((index1 - index0).dot(thumb_side.normalized()), 1e-3) << twin::toString(side);
    // The palm faces +x in both DG-5F palm frames.
    EXPECT_GT((tipInPalm(abducted, "1_tip") - thumb_side).x(), 1e-3) << twin::toString(side);
  }
}

TEST(HandMap, GlitchesAreRefusedAndTheLastTargetsHeld) {
  const HandMap map = presetMap("manus_dg5f_egopi", HandSide::kRight);
  HandTargets t = map.initialTargets();
  map.map(kCurled.data(), 20, t);
  const Eigen::VectorXd good = t.q;
  for (double bad : {double(NAN), double(INFINITY), 181.0, -400.0}) {
    auto q = kCurled;
    q[7] = bad;
    map.map(q.data(), 20, t);
    EXPECT_FALSE(t.valid);
    EXPECT_NE(t.problem.find("input 7"), std::string::npos) << t.problem;
    EXPECT_EQ(t.q, good);
    EXPECT_TRUE(t.q.allFinite());
  }
  map.map(kCurled.data(), 19, t);
  EXPECT_FALSE(t.valid);
  EXPECT_NE(t.problem.find("got 19"), std::string::npos);
}

TEST(HandMap, UnknownJointListsTheHandsJoints) {
  HandMapConfig config = loadHandMap(resolveHandMap("manus_dg5f_egopi", mapsDir()));
  config.outputs[3].joint = "1_9";
  try {
    HandMap(config, test::preset("r1pro_tesollo"), HandSide::kRight);
    FAIL() << "expected an error";
  } catch (const twin::ModelError& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("rj_dg_1_9"), std::string::npos) << m;
    EXPECT_NE(m.find("rj_dg_5_4"), std::string::npos) << m;   // the valid names
    EXPECT_NE(m.find("outputs[3]"), std::string::npos) << m;
  }
  // A DG-5F map on the Inspire robot.
  HandMapConfig dg = loadHandMap(resolveHandMap("manus_dg5f_egopi", mapsDir()));
  EXPECT_THROW(HandMap(dg, test::preset("r1pro_inspire"), HandSide::kLeft), twin::ModelError);
}

TEST(HandMap, MimicFollowerCannotBeMapped) {
  HandMapConfig config = loadHandMap(resolveHandMap("manus_inspire", mapsDir()));
  config.outputs[2].joint = "index_intermediate";
  try {
    HandMap(config, test::preset("r1pro_inspire"), HandSide::kRight);
    FAIL();
  } catch (const twin::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("map its leader"), std::string::npos) << e.what();
  }
}

TEST(HandMap, BadFilesNameFileLineAndField) {
  test::TempDir dir;
  const std::string head =
      "name: t\ninput: manus\nunits: deg\njoints: {left: 'lj_dg_{}', right: 'rj_dg_{}'}\n";
  struct Case {
    std::string body, expect;
  } cases[] = {
      {"name: t\nunits: deg\njoints: {left: 'a{}', right: 'b{}'}\noutputs: [{joint: x, terms: [{input: 0}]}]\n",
       "field 'input': missing"},
      {head + "outputs:\n  - {joint: 1_1, terms: [{input: 20}]}\n", "line 6: field 'outputs[0].terms[0].input'"},
      {head + "outputs:\n  - {joint: 1_1, terms: [{input: 2}], scael: 2}\n", "unknown key"},
      {head + "outputs:\n  - {joint: 1_1, terms: [{input: 2}]}\n  - {joint: 1_1, terms: [{input: 3}]}\n",
       "mapped twice"},
      {head + "signs: {left: [1, -1]}\noutputs:\n  - {joint: 1_1, terms: [{input: 2}]}\n",
       "expected a list of 1 signs"},
      {head + "outputs:\n  - joint: 1_1\n    cases:\n      - {when: [{input: 1, above: 3}], terms: [{input: 2}]}\n",
       "otherwise branch"},
      {head + "outputs:\n  - joint: 1_1\n    cases:\n      - {when: [{input: 1, above: 3, below: 2}], terms: [{input: 2}]}\n"
              "      - {terms: [{input: 2}]}\n",
       "exactly one of 'above' or 'below'"},
      {"name: t\ninput: manus\nunits: grad\njoints: {left: 'a{}', right: 'b{}'}\noutputs: []\n", "unknown units 'grad'"},
      {"name: t\ninput: manus\nunits: deg\njoints: {left: 'a', right: 'b{}'}\noutputs: []\n", "joints.left"},
      {head + "outputs:\n  - {joint: 1_1, terms: [{input: 2}], scale: .nan}\n", "expected a finite number"},
      {head + "repair: {margin_mm: -1}\noutputs: []\n", "field 'repair.margin_mm'"},
      {head + "repair: {max_iterations: 2.5}\noutputs: []\n", "field 'repair.max_iterations'"},
      {head + "repair: {margin: 0.2}\noutputs: []\n", "unknown key"},
  };
  for (const auto& c : cases) {
    const std::string path = dir.write("map.yaml", c.body);
    try {
      loadHandMap(path);
      ADD_FAILURE() << "no error for:\n" << c.body;
    } catch (const twin::ModelError& e) {
      const std::string m = e.what();
      EXPECT_NE(m.find(path), std::string::npos) << m;
      EXPECT_NE(m.find(c.expect), std::string::npos) << "want '" << c.expect << "' in: " << m;
    }
  }
  EXPECT_THROW(resolveHandMap("no_such_map", mapsDir()), twin::ModelError);
  try {
    resolveHandMap("no_such_map", mapsDir());
  } catch (const twin::ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("manus_dg5f_egopi"), std::string::npos) << e.what();
  }
}

// A map's repair: block: lengths in mm, the rest as the solver takes them;
// absent, the defaults (PoseRepairOptions{}) are the replay's.
TEST(HandMap, RepairBlockReadsInMillimetres) {
  test::TempDir dir;
  const std::string head = "name: t\ninput: manus\nunits: deg\njoints: {left: 'lj_dg_{}', right: 'rj_dg_{}'}\n";
  const HandMapConfig plain = loadHandMap(dir.write("a.yaml", head + "outputs: [{joint: 1_1, terms: [{input: 2}]}]\n"));
  EXPECT_FALSE(plain.repair);
  const HandMapConfig c = loadHandMap(dir.write(
      "b.yaml", head + "repair: {margin_mm: 0.5, allowed_depth_mm: 2, tolerance_mm: 0.05, activation_mm: 4,\n"
                       "         smoothness: 0.3, max_iterations: 7, step_rad: 0.1, max_sweeps: 50}\noutputs: [{joint: 1_1, terms: [{input: 2}]}]\n"));
  ASSERT_TRUE(c.repair);
  EXPECT_DOUBLE_EQ(c.repair->margin, 0.0005);
  EXPECT_DOUBLE_EQ(c.repair->allowed_depth, 0.002);
  EXPECT_DOUBLE_EQ(c.repair->tolerance, 0.00005);
  EXPECT_DOUBLE_EQ(c.repair->activation, 0.004);
  EXPECT_DOUBLE_EQ(c.repair->smoothness, 0.3);
  EXPECT_EQ(c.repair->max_iterations, 7);
  EXPECT_DOUBLE_EQ(c.repair->step, 0.1);
  EXPECT_EQ(c.repair->max_sweeps, 50);
  const HandMapConfig some = loadHandMap(dir.write("c.yaml", head + "repair: {max_iterations: 3}\noutputs: [{joint: 1_1, terms: [{input: 2}]}]\n"));
  ASSERT_TRUE(some.repair);
  EXPECT_EQ(some.repair->max_iterations, 3);
  EXPECT_DOUBLE_EQ(some.repair->margin, twin::PoseRepairOptions{}.margin) << "the rest keep their defaults";
}

// `egotwin audit --repair` repairs with the map's block: its report names the settings it used.
TEST(HandMap, TheAuditRepairsWithTheMapsBlock) {
  test::TempDir dir;
  std::ifstream in(mapsDir() + "/manus_dg5f_egopi.yaml");
  std::string text((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  text += "repair: {max_iterations: 3, allowed_depth_mm: 1.5}\n";
  const std::string map = dir.write("map.yaml", text), log = (dir.path() / "log.jsonl").string();
  std::string out;
  const std::string egotwin = test::shellQuote(test::egotwinBinary());
  ASSERT_EQ(test::run(egotwin + " synth-log --duration 1 --out " + test::shellQuote(log) + " 2>&1", out), 0) << out;
  ASSERT_EQ(test::run(egotwin + " audit " + test::shellQuote(log) + " --mapping " + test::shellQuote(map) +
                          " --repair --out " + test::shellQuote((dir.path() / "audit").string()) + " 2>&1",
                      out),
            0)
      << out;
  const auto report = nlohmann::json::parse(std::ifstream(dir.path() / "audit/report.json"));
  ASSERT_EQ(report["mappings"].size(), 1u);
  const auto& settings = report["mappings"].begin().value()["repair"]["settings"];
  EXPECT_EQ(settings["max_iterations"], 3) << settings;
  EXPECT_DOUBLE_EQ(settings["allowed_depth_m"].get<double>(), 0.0015) << settings;
  EXPECT_DOUBLE_EQ(settings["margin_m"].get<double>(), twin::PoseRepairOptions{}.margin) << settings;
}

TEST(HandMap, PresetsAreListed) {
  const auto names = listHandMaps(mapsDir());
  for (const char* n : {"hamer_dg5f_egopi", "manus_dg5f_egopi", "manus_dg5f_tesollo", "manus_inspire"})
    EXPECT_NE(std::find(names.begin(), names.end(), n), names.end()) << n;
}

TEST(Manus, BothNamingSchemesReadBySet) {
  const auto& old_names = manusSlotNames(ManusScheme::kSdk31);
  const auto& new_names = manusSlotNames(ManusScheme::kSdk32);
  EXPECT_EQ(old_names[1], "ThumbMCPStretch");
  EXPECT_EQ(new_names[2], "ThumbMCPStretch");  // the trap: one name, two slots
  std::vector<std::pair<std::string, double>> named;
  for (int i = 19; i >= 0; --i) named.push_back({new_names[i], double(i)});
  ManusScheme s;
  s = detectManusScheme({new_names.begin(), new_names.end()});
  EXPECT_EQ(s, ManusScheme::kSdk32);
  GloveValues v = gloveFromNamed(named);
  for (int i = 0; i < 20; ++i) EXPECT_EQ(v[i], i);
  named.clear();
  for (int i = 0; i < 20; ++i) named.push_back({"LeftFinger" + old_names[i], 100.0 + i});
  EXPECT_EQ(detectManusScheme({old_names.begin(), old_names.end()}), ManusScheme::kSdk31);
  v = gloveFromNamed(named);
  EXPECT_EQ(v[1], 101.0);  // ThumbMCPStretch is slot 1 under 3.1
  EXPECT_EQ(detectManusScheme({manusSlotNames(ManusScheme::kCoreCsv).begin(),
                               manusSlotNames(ManusScheme::kCoreCsv).end()}),
            ManusScheme::kCoreCsv);
}

TEST(Manus, BadGloveInput) {
  const auto& names = manusSlotNames(ManusScheme::kSdk31);
  std::vector<std::pair<std::string, double>> named;
  for (int i = 0; i < 20; ++i)
    if (i != 4) named.push_back({names[i], 0.0});
  try {
    gloveFromNamed(named);
    FAIL();
  } catch (const GloveError& e) {
    EXPECT_NE(std::string(e.what()).find("IndexSpread is missing"), std::string::npos) << e.what();
  }
  EXPECT_THROW(gloveFromValues(std::vector<double>(19, 0.0)), GloveError);
  // A mixed set: the old thumb with one new thumb name.
  std::vector<std::string> mixed(names.begin(), names.end());
  mixed[0] = "ThumbCMCSpread";
  EXPECT_THROW(detectManusScheme(mixed), GloveError);
  GloveValues v{};
  EXPECT_TRUE(checkGlove(v).ok);
  v[3] = 190;
  EXPECT_FALSE(checkGlove(v).ok);
  EXPECT_EQ(checkGlove(v).slot, 3);
  v[3] = NAN;
  EXPECT_FALSE(checkGlove(v).ok);
}

}  // namespace
}  // namespace egotwin::retarget
