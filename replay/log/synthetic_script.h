// Private to replay/log/: what the synthetic operator (synthetic_operator.cc)
// makes its logs of: random numbers of its own, the hand shapes
// (synthetic_hands.cc), wrist poses and the script of steps
// (synthetic_script.cc), and the scenarios' scripts (synthetic_scenarios.cc).
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdint>
#include <initializer_list>
#include <random>
#include <string>
#include <vector>

#include "replay/log/synthetic_operator.h"
#include "twin/human_hand.h"

namespace egotwin::replay::synthetic {

using twin::HandAngles;
using twin::HandSide;

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;
constexpr HandSide kSides[2] = {HandSide::kLeft, HandSide::kRight};

// Random numbers: std::mt19937's output is fixed by the standard, the
// distributions of <random> are not, so the transforms are written here.

// Independent streams from one seed and scenario (std::seed_seq is
// specified too).
enum Stream : unsigned {
  kLayoutStream = 1,
  kSwayStream,
  kGloveStream,  // + side index
  kControllerStream = kGloveStream + 2,
  kHeadsetStream = kControllerStream + 2,
  kKeypointStream,  // + side index
  kBiasStream = kKeypointStream + 2,
};

class Random {
 public:
  Random(unsigned seed, SynthScenario scenario, unsigned stream) {
    std::seed_seq seq{seed, static_cast<unsigned>(scenario), stream, 0x5e17u};
    engine_.seed(seq);
  }
  // [0, 1), 53 random bits.
  double uniform() {
    const std::uint64_t a = engine_() >> 5, b = engine_() >> 6;
    return (static_cast<double>(a) * 67108864.0 + static_cast<double>(b)) / 9007199254740992.0;
  }
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  // lo..hi inclusive.
  int integer(int lo, int hi) { return lo + std::min(hi - lo, static_cast<int>(uniform() * (hi - lo + 1))); }
  // Standard normal (Box-Muller, the second value kept for the next call).
  double normal() {
    if (has_spare_) {
      has_spare_ = false;
      return spare_;
    }
    const double u = 1.0 - uniform();  // (0, 1]
    const double v = uniform();
    const double r = std::sqrt(-2.0 * std::log(u));
    spare_ = r * std::sin(2 * kPi * v);
    has_spare_ = true;
    return r * std::cos(2 * kPi * v);
  }
  Eigen::Vector3d normal3(double sigma) {
    const double x = normal(), y = normal(), z = normal();
    return sigma * Eigen::Vector3d(x, y, z);
  }

 private:
  std::mt19937 engine_;
  bool has_spare_ = false;
  double spare_ = 0;
};

// ---------------------------------------------------------------------------
// Hand shapes (synthetic_hands.cc): anatomical angles (twin/human_hand.h),
// rad, written there in degrees.

// A hand at rest: fingers slightly curled, more so toward the little finger.
HandAngles relaxedHand();
// Opened flat for the exercise.
HandAngles openHand();
HandAngles fistHand();
// Fingers fanned, thumb swung away from the palm.
HandAngles spreadHand();
// Opened wide before closing on an object.
HandAngles preshapeHand();
// A power grasp of a tomato (a 6-7 cm sphere).
HandAngles sphereGrasp();
// A power grasp of a small box (6 cm across).
HandAngles boxGrasp();
// A soft object squeezed: the bear doll.
HandAngles squeezeGrasp();
// Thumb tip to the tip of finger f (0 index .. 3 pinky), solved on the human
// hand model: the thumb's four angles and the finger's MCP and PIP flexion
// (DIP following at 0.6 of the PIP) bring the tip keypoints `gap_m` apart
// (0.012 m: the finger pads touch; more: an object between them), staying
// near a nominal pinch; the other fingers rest half-extended. Damped
// Gauss-Newton with a finite-difference Jacobian and box limits.
HandAngles pinchHand(const twin::HumanHandModel& model, int f, double gap_m = 0.012);
// A tripod grasp of a 5 cm block: thumb, index and middle around it.
HandAngles tripodGrasp(const twin::HumanHandModel& model);

// ---------------------------------------------------------------------------
// Wrist poses in the layout frame (synthetic_script.cc; robot axes: +x
// forward, +y left, +z up).

// The robot's head frame sits at the ZED Mini's left lens, 6 cm left of the
// torso's midline: the task layouts are centred on the midline.
constexpr double kMidline = -0.06;  // m, y of the torso's midline in the head (and layout) frame

// The layout frame Layout in the robot's head frame (synthetic_script.cc says
// how it is placed).
Eigen::Isometry3d layoutInHead();

// The human wrist frame Wrist (twin/human_hand.h) in Hand: fingers along x, the
// back of the hand on the right hand's -y (on the left hand's +y).
Eigen::Matrix3d humanWristInHand(HandSide side);

// The R1 Pro wrist (arm_link7) at p_HeadWrist, the hand turned as
// synthetic_script.cc's handOrientation says.
Eigen::Isometry3d wristPose(HandSide side, const Eigen::Vector3d& p_HeadWrist, double pitch_deg, double pronation_deg,
                            double inward_deg);

// ---------------------------------------------------------------------------
// The script: steps on one clock, each moving some hands to new targets.

struct HandTarget {
  Eigen::Vector3d p = Eigen::Vector3d::Zero();  // m, wrist in the layout frame
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();
  HandAngles shape{};  // rad
};

struct Step {
  std::string label;
  double start = 0, end = 0;         // s, on the script's clock
  std::array<HandTarget, 2> target;  // [left, right], at the step's end
};

// A value on a decimal grid: the nearest double to n / scale (so it prints
// short), scale a power of ten.
inline double quantize(double x, double scale) { return std::round(x * scale) / scale; }
constexpr double kMicroseconds = 1e6;  // per s: the clock's resolution

class Script {
 public:
  explicit Script(std::array<HandTarget, 2> rest) : start_(rest), now_(rest) {}

  struct Move {
    HandSide side;
    const Eigen::Isometry3d* wrist;  // null: keep the wrist
    const HandAngles* shape;         // null: keep the shape
  };
  // One step of `duration` s: the given hands move, the others hold.
  void step(const std::string& label, double duration, std::initializer_list<Move> moves = {});
  // Back to where the script started (both hands).
  void returnToStart(const std::string& label, double duration);
  // Then every step of `next`, which starts where this script is now (at
  // its start, after returnToStart).
  void append(const Script& next);

  double duration() const { return steps_.empty() ? 0 : steps_.back().end; }  // s
  // Where a hand started (its rest).
  const HandTarget& start(HandSide side) const { return start_[TeleopLog::index(side)]; }

  // Both hands at time t (s); t past the end repeats the script.
  std::array<HandTarget, 2> at(double t) const;

  // The labels over [0, duration]: consecutive steps with one label merged,
  // the script repeated as needed, the last one cut at `duration`.
  std::vector<Subtask> subtasks(double duration) const;

 private:
  void push(const std::string& label, double duration);

  std::array<HandTarget, 2> start_, now_;
  std::vector<Step> steps_;
};

inline Script::Move move(HandSide side, const Eigen::Isometry3d& wrist, const HandAngles& shape) {
  return {side, &wrist, &shape};
}
inline Script::Move moveWrist(HandSide side, const Eigen::Isometry3d& wrist) { return {side, &wrist, nullptr}; }
inline Script::Move moveHand(HandSide side, const HandAngles& shape) { return {side, nullptr, &shape}; }

Eigen::Isometry3d isometry(const HandTarget& t);

// ---------------------------------------------------------------------------
// The scenarios (synthetic_scenarios.cc).

struct Task {
  std::string instruction;
  Script script;
};

// The calibration segment, then the task: with the wrists at the task's
// rest, each calibration pose (calibration_poses.h) made twice, a 0.5 s move
// and a 2.5 s hold, labelled "calibrate: <pose>"; then back to the rest
// shapes and the task.
Task withCalibrationSegment(const Task& task, const twin::HumanHandModel& hand);

// The scenario's task, its layout varied by `seed`.
Task makeTask(SynthScenario scenario, unsigned seed, const twin::HumanHandModel& hand);

}  // namespace egotwin::replay::synthetic
