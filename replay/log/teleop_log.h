// The teleop log: what one recording holds, whatever file it came from.
// Native logs are one .jsonl or .csv file (docs/log-format.md); importers
// (MANUS Core CSV, EgoDex HDF5, keypoint CSVs) fill the same model.
//
// Ports: in  a log file (replay/log/log_io.h) or an importer (replay/log/importers.h),
//            or the synthetic operator (replay/log/synthetic_operator.h);
//        out TeleopLog, streams in time order, to the Timeline, replay and audit.
#pragma once

#include <Eigen/Geometry>

#include <algorithm>
#include <array>
#include <cmath>
#include <limits>
#include <map>
#include <string>
#include <utility>
#include <vector>

#include "retarget/manus.h"
#include "twin/hand_side.h"
#include "twin/human_hand.h"

namespace egotwin::replay {

// 20 Manus ergonomics values of one hand, slot order.
struct GloveSample {
  double t = 0;                   // s, from the log's start
  retarget::GloveValues values{};  // deg
};

// A rigid pose: a controller relative to the headset (OpenXR axes unless the
// log's metadata says unity), or the headset in the world.
struct PoseSample {
  double t = 0;  // s
  Eigen::Vector3d p = Eigen::Vector3d::Zero();                   // m
  Eigen::Quaterniond q = Eigen::Quaterniond::Identity();         // unit, (x, y, z, w) in files
};

// 21 hand keypoints (HaMeR / OpenPose order) in one frame for the whole log
// (LogMetadata::keypoint_frame).
struct KeypointSample {
  double t = 0;                 // s
  twin::HandKeypoints points;   // m
  double confidence = 1;        // 0-1, the lowest per-keypoint tracking confidence (1: none given)
};

// The robot's own joint positions, as a recording of the real robot holds
// them (a ROS 2 bag's sensor_msgs/JointState): what a replay compares its
// twin against. Every sample has one position per name.
struct RobotJointSample {
  double t = 0;                   // s
  std::vector<double> position;   // rad (revolute) or m (prismatic), in RobotJoints::names order
};
struct RobotJoints {
  std::vector<std::string> names;  // joint names as the robot publishes them
  std::vector<RobotJointSample> samples;
  bool empty() const { return samples.empty(); }
};

struct Subtask {
  double start = 0, end = 0;  // s
  std::string text;
};

struct LogMetadata {
  std::string operator_name;
  std::string robot;           // the robot the recording was made for, if any
  std::string hand;            // dg5f, inspire, human, ...
  std::string source;          // native, manus-csv, egodex, keypoints-csv, synthetic
  retarget::ManusScheme glove_scheme = retarget::ManusScheme::kSdk32;
  std::string angle_units = "deg";     // of the glove values: deg (rad is refused: docs/log-format.md)
  std::string length_units = "m";
  std::string xr_convention = "openxr";  // openxr or unity, of the controller poses
  std::string keypoint_frame = "headset";  // camera, headset, world or wrist (wrist-relative)
  bool synthetic = false;
  std::map<std::string, std::string> extra;  // any other key, kept as text
};

// The standard keys as the native formats name and write them, in their
// order, values as text (`extra` not included).
std::vector<std::pair<std::string, std::string>> standardMetadata(const LogMetadata& m);

struct TeleopLog {
  std::string file;  // where it was read from ("" when built in memory)
  LogMetadata meta;
  std::string task;  // the task instruction
  std::array<std::vector<GloveSample>, 2> glove;          // [side], in time order
  std::array<std::vector<PoseSample>, 2> controller;      // [side], in the headset frame
  std::vector<PoseSample> headset;                        // in the world, optional
  std::array<std::vector<KeypointSample>, 2> keypoints;   // [side], optional
  RobotJoints robot_state;                                // the real robot's measured joints, optional
  std::vector<Subtask> subtasks;

  static int index(twin::HandSide side) { return side == twin::HandSide::kLeft ? 0 : 1; }
  std::vector<GloveSample>& gloveOf(twin::HandSide s) { return glove[index(s)]; }
  const std::vector<GloveSample>& gloveOf(twin::HandSide s) const { return glove[index(s)]; }
  std::vector<PoseSample>& controllerOf(twin::HandSide s) { return controller[index(s)]; }
  const std::vector<PoseSample>& controllerOf(twin::HandSide s) const { return controller[index(s)]; }
  std::vector<KeypointSample>& keypointsOf(twin::HandSide s) { return keypoints[index(s)]; }
  const std::vector<KeypointSample>& keypointsOf(twin::HandSide s) const { return keypoints[index(s)]; }
};

// The log cut to its first `seconds` (from its earliest sample): later
// samples are dropped and subtasks end there, for previews and short clips.
inline void keepFirstSeconds(TeleopLog& log, double seconds) {
  double start = std::numeric_limits<double>::infinity();
  auto first = [&](const auto& samples) {
    if (!samples.empty()) start = std::min(start, samples.front().t);
  };
  for (int s = 0; s < 2; ++s) {
    first(log.glove[s]);
    first(log.controller[s]);
    first(log.keypoints[s]);
  }
  first(log.headset);
  first(log.robot_state.samples);
  if (!std::isfinite(start)) return;
  const double end = start + seconds;
  auto cut = [end](auto& samples) {
    samples.erase(std::remove_if(samples.begin(), samples.end(), [end](const auto& x) { return x.t > end; }),
                  samples.end());
  };
  for (int s = 0; s < 2; ++s) {
    cut(log.glove[s]);
    cut(log.controller[s]);
    cut(log.keypoints[s]);
  }
  cut(log.headset);
  cut(log.robot_state.samples);
  log.subtasks.erase(std::remove_if(log.subtasks.begin(), log.subtasks.end(),
                                    [end](const Subtask& x) { return x.start >= end; }),
                     log.subtasks.end());
  for (auto& x : log.subtasks) x.end = std::min(x.end, end);
}

// A log file that cannot be read as given: names the file and line.
class LogError : public std::runtime_error {
 public:
  LogError(const std::string& file, long line, const std::string& what)
      : std::runtime_error(file + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " + what),
        file_(file),
        line_(line) {}
  const std::string& file() const { return file_; }
  long line() const { return line_; }

 private:
  std::string file_;
  long line_;
};

}  // namespace egotwin::replay
