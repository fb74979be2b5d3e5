// Operator calibration: one operator's glove bias, fitted from calibration
// poses (docs/repair.md, "Operator calibration").
//
// An operator's glove reads each of its 20 values as gain * true + offset
// (a hand larger or smaller than the glove's model, a sensor seated off
// its joint). Given calibration poses whose true values are known (a flat
// open hand, a fist, the thumb pinched to each finger, the fingers spread),
// the bias is fitted by least squares against the poses' robot targets:
// the hand map of the corrected readings against the hand map of the known
// values (the map's own robot space, rad), with the known readings
// themselves as a weak second term, so that an input the map does not pass
// to any joint (or only through a case's condition) is still fitted, and a
// weaker third pulling each gain to 1, which decides only where the poses
// do not (a value they all hold alike).
// Levenberg-Marquardt over the 40 numbers per hand, numerical Jacobians.
// The result is applied to a log's glove values before the map:
// true = (reading - offset) / gain.
//
// Ports: in  per hand the calibration poses (measured and known readings,
//            in the map's input units), the hand map;
//        out GloveBias per hand, with the fit's residuals; an overlay YAML.
// Called by `egotwin calibrate` and the replay (--calibration-overlay).
#pragma once

#include <array>
#include <optional>
#include <string>
#include <vector>

#include "retarget/hand_map.h"

namespace egotwin::retarget {

// reading = gain * true + offset, per glove value (offset in the map's input units).
struct GloveBias {
  std::array<double, 20> gain, offset;
  GloveBias() { gain.fill(1.0), offset.fill(0.0); }
  // The true values of one reading.
  std::array<double, 20> correct(const std::array<double, 20>& reading) const;
};

struct CalibrationPose {
  std::string name;
  std::array<double, 20> measured;  // what the glove read (a hold's median)
  std::array<double, 20> known;     // what the pose is
};

struct CalibrationFit {
  GloveBias bias;
  // Per value, whether the poses tell its gain: their known readings span at
  // least kGainSpan. Where not (the middle finger's spread is 0 in every
  // pose: it is what spread is measured from), the gain stays 1 and only the
  // offset is fitted.
  std::array<bool, 20> gain_identified{};
  double rms_target_rad = 0;   // robot targets of the corrected readings against the known, rms over joints and poses
  double rms_reading = 0;      // corrected readings against the known, rms (input units)
  double rms_target_rad_before = 0;  // the same without correction
  int iterations = 0;
};

inline constexpr double kGainSpan = 2.0;  // input units (deg for Manus)

// Throws std::invalid_argument with fewer than 2 poses.
CalibrationFit fitGloveBias(const HandMap& map, const std::vector<CalibrationPose>& poses);

// Both hands' bias, as `egotwin calibrate` writes it.
struct OperatorCalibration {
  std::string file;      // where it was read from
  std::string hand_map;  // the map it was fitted through (informative)
  std::array<std::optional<GloveBias>, 2> hands;  // by twin::HandSide index: left, right
};

// YAML: {hand_map: NAME, left: {gain: [20], offset: [20]}, right: {...}}.
// Throws twin::ModelError naming the file, line and field.
OperatorCalibration loadOperatorCalibration(const std::string& path);
std::string operatorCalibrationYaml(const OperatorCalibration& c, const std::string& comment);

}  // namespace egotwin::retarget
