// The calibration poses of an operator calibration (retarget/
// operator_calibration.h) as a log holds them: the poses an operator is
// asked to make and their known glove readings, and the holds of a log
// where they are made.
//
// The poses are the hand exercise's (synthetic_scenarios.cc), which is the
// calibration segment of the synthetic operator: "open hand", "fist",
// "pinch thumb to index|middle|ring|little", "spread fingers". A log marks
// them by subtask label (the label itself, or "calibrate: " and the label),
// or the caller gives time ranges. Of each segment the last half is taken
// (the hold after the move into the pose), and its per-value mean, a tenth
// of the samples trimmed off each end, is the pose's reading.
//
// Ports: in  a TeleopLog (glove samples, subtasks), optional time ranges;
//        out CalibrationPoses per hand; a log with an overlay applied.
// Called by `egotwin calibrate` and the replay (--calibration-overlay).
#pragma once

#include <string>
#include <vector>

#include "replay/log/teleop_log.h"
#include "retarget/operator_calibration.h"

namespace egotwin::replay {

// The pose names, in the order the exercise makes them.
const std::vector<std::string>& calibrationPoseNames();

// A pose's known glove readings (Manus degrees, enum slot order) for one
// hand of the standard human hand. Throws std::invalid_argument for a name
// not in calibrationPoseNames().
retarget::GloveValues knownReadings(const std::string& pose, twin::HandSide side);

// A pose held between two times of the log (s).
struct PoseSegment {
  std::string pose;
  double start = 0, end = 0;
};
// "NAME=T0:T1" (s); throws std::invalid_argument saying what is wrong.
PoseSegment parsePoseSegment(const std::string& text);

// The log's segments: `given` where not empty, else its subtasks whose
// label names a pose.
std::vector<PoseSegment> calibrationSegments(const TeleopLog& log, const std::vector<PoseSegment>& given);

// One hand's poses from those segments (a segment with fewer than 3 glove
// samples in its hold is left out). Throws std::runtime_error naming the
// segment when its pose is unknown.
std::vector<retarget::CalibrationPose> calibrationPosesOf(const TeleopLog& log, twin::HandSide side,
                                                          const std::vector<PoseSegment>& segments);

// The log's glove readings corrected by the overlay's bias, hand by hand
// (a hand the overlay leaves out is kept).
void applyOperatorCalibration(TeleopLog& log, const retarget::OperatorCalibration& calibration);

}  // namespace egotwin::replay
