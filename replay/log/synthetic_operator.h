// A synthetic operator: teleop logs as a Manus + Quest rig would record
// them, for a hand exercise and the three Ego-Pi tasks, deterministic for a
// given seed.
//
// Ports: in  SynthOptions (scenario, rate, noise, dropouts, seed) and a
//            WristCalibration file (assets/calibration/quest_r1pro.yaml);
//        out a TeleopLog in memory: both gloves (Manus degrees), both
//            controllers (OpenXR, headset-relative), the headset in the
//            world, subtask labels, optionally 21 keypoints per hand.
// Called by tests, the shipped sample logs and `egotwin synth-log`.
//
// How a log is made. A scenario is a script of steps on one clock; each step
// moves either hand to a new target (a wrist pose X_HeadWrist in the robot's
// head frame, twin::kHeadFrame, and a hand shape in anatomical angles) with
// a minimum-jerk profile; a step with no new target is a hold. Steps carry
// subtask labels; consecutive steps with one label form one Subtask. The
// wrists get a slow sway (~2 mm, 0.2-0.8 Hz) on top; the wrist pose becomes
// the controller pose a Quest would report through controllerForWrist and the
// calibration, the hand shape becomes glove degrees through
// twin::anatomicalToManus (the same on both gloves). Tracking
// noise is then added, samples are dropped in bursts and timestamps
// jittered, per stream and independently. Values are written at a sensor's
// resolution (glove 0.001 deg, positions 0.01 mm, times 1 us; quaternions
// exact), which keeps a written log's numbers short. Object positions vary
// by up to 1 cm with the seed. A scenario ends in the pose it starts from,
// so a duration longer than its natural length repeats it.
//
// Random numbers come from std::mt19937 (fully specified by the standard)
// through this file's own uniform and normal transforms, so a seed gives the
// same log on any standard library.
#pragma once

#include <array>
#include <string>
#include <utility>
#include <vector>

#include "replay/log/teleop_log.h"
#include "retarget/operator_calibration.h"

namespace egotwin::replay {

enum class SynthScenario { kHandExercise, kTomatoSorting, kBoxing, kPackaging };

// "hand-exercise", "tomato-sorting", "boxing", "packaging".
const char* toString(SynthScenario scenario);
// The inverse; throws std::invalid_argument listing the valid names.
SynthScenario parseSynthScenario(const std::string& text);
// All four, in declaration order.
const std::vector<SynthScenario>& allSynthScenarios();

struct SynthOptions {
  SynthScenario scenario = SynthScenario::kHandExercise;
  double duration_s = 0;  // s; 0: the scenario's natural length
  double rate_hz = 100;   // Hz, every stream
  unsigned seed = 1;
  double glove_noise_deg = 0.8;          // deg, std of white noise per glove value
  double position_noise_m = 0.001;       // m, std per axis of controller (and keypoint) positions
  double orientation_noise_rad = 0.003;  // rad, std per axis of a controller's rotation noise
  double dropout_rate = 0.005;           // fraction of samples dropped per stream, in bursts of 5-15
  double jitter_s = 0.001;               // s, timestamps move by up to this (capped at 0.45 / rate_hz)
  bool keypoints = false;                // also 21 keypoints per hand, in the headset frame
  // The operator's glove bias: each value read as gain * true + offset,
  // gain uniform in 1 +- bias_gain and offset in +- bias_offset_deg, drawn
  // per hand and value from the seed (operatorBias below); 0, 0: none.
  double bias_gain = 0;
  double bias_offset_deg = 0;
  // The log starts with a calibration segment (withCalibrationSegment in
  // synthetic_script.h: each calibration pose twice, held 2.5 s, labelled
  // "calibrate: <pose>"), the scenario after it.
  bool calibration_segment = false;
  std::string calibration_path;          // "": assets/calibration/quest_r1pro.yaml
};

// s, the scenario's script length (the duration used when duration_s is 0).
double naturalDuration(SynthScenario scenario);

// The log: meta.synthetic, source "synthetic", operator "synthetic", robot
// "r1pro_tesollo", hand "dg5f", glove scheme 3.2, extra {scenario, seed};
// the task instruction in task. Poses and keypoints (when asked for) are in
// the calibration's XR convention (OpenXR unless it says unity, and then
// meta.xr_convention says so too); keypoints lie in the headset frame, like
// the controller poses. Throws
// std::invalid_argument for options out of range (non-positive rate,
// negative duration or noise, dropout_rate outside [0, 0.5]) and
// twin::ModelError for a bad calibration file.
TeleopLog synthesizeLog(const SynthOptions& options);

// The glove bias synthesizeLog applies for these options, per hand (left,
// right): the truth a calibration is checked against.
std::array<retarget::GloveBias, 2> operatorBias(const SynthOptions& options);

// The sample logs to ship in assets/logs/: file name -> options (each at
// most 20 s at 100 Hz, no keypoints).
std::vector<std::pair<std::string, SynthOptions>> shippedSampleLogs();

}  // namespace egotwin::replay
