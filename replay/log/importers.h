// Importers: recordings made by other tools, read into the same TeleopLog
// as the native logs (replay/log/log_io.h).
//
// Ports: in  a MANUS Core CSV export (one glove), an Apple EgoDex HDF5
//            episode (both hands, head camera), or a keypoint CSV (HaMeR /
//            MediaPipe output, one or two hands);
//        out TeleopLog (streams in time order, t from 0 s) plus a
//            LogReadReport of counted, non-fatal oddities.
// Called by the CLI and the tests.
//
// What each format fills:
//   manus-csv      glove[side] (deg, ManusScheme::kCoreCsv), t from
//                  Elapsed_Time_In_Milliseconds. No wrist pose: the export
//                  has none (meta.extra["wrist_pose"] = "none", and a warning).
//   egodex         keypoints[both] in the headset frame (the head camera's
//                  OpenCV axes turned into OpenXR's view axes: keypoint_frame
//                  "headset"), controller[both] = the grip pose rebuilt from
//                  each frame's keypoints (retarget::gripFromKeypoints),
//                  headset = the head camera in the ARKit world (y up);
//                  t = frame / 30 s (EgoDex has no per-frame times).
//                  Keypoints below ImportOptions::min_confidence hold their
//                  last confident value; KeypointSample::confidence is the
//                  frame's lowest joint confidence as recorded. Every root
//                  attribute is kept as meta.extra["egodex.<name>"].
//   keypoints-csv  keypoints[side or both] in the camera frame (OpenCV axes:
//                  x right, y down, z forward; keypoint_frame "camera"), m.
//   npy            keypoints[side] from a .npy array (or a .npz member)
//                  shaped (N, 21, 3), at --fps, in ImportOptions::frame
//                  (wrist, camera or headset); in the headset frame the
//                  controller is rebuilt from the keypoints, as for EgoDex.
//   pose-csv       headset (world) and controller[side] (relative to the
//                  headset) from an XR app's pose CSV, converted from
//                  ImportOptions::convention into OpenXR axes.
//   aria-mps       keypoints[both] from Project Aria MPS hand tracking (the
//                  device frame turned into the headset frame), the
//                  controller rebuilt from them, headset from the MPS
//                  closed-loop trajectory (ImportOptions::trajectory).
//   rosbag2        a ROS 2 bag (folder, .mcap or .db3): by the topic map,
//                  robot_state from a JointState topic, headset and
//                  controller[side] from PoseStamped or TF topics (turned
//                  into OpenXR axes, controllers relative to the headset),
//                  glove[side] from Float64MultiArray or MANUS ManusGlove
//                  topics; t from the header stamps (or receive times).
// Every importer records meta.extra["rate_hz"] (the median sample rate),
// rebases t so that the first sample is at 0 s, and states what it assumed
// about the file (frames, units, conventions, time) as
// meta.extra["assumed.<topic>"] (statedAssumptions).
#pragma once

#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "replay/log/log_io.h"
#include "replay/log/teleop_log.h"
#include "twin/hand_side.h"

namespace egotwin::replay {

enum class ImportFormat { kManusCsv, kEgoDex, kKeypointsCsv, kNpy, kPoseCsv, kAriaMps, kRosbag2 };
// "manus-csv", "egodex", "keypoints-csv", "npy", "pose-csv", "aria-mps", "rosbag2".
const char* toString(ImportFormat format);
// The inverse; throws std::invalid_argument listing the valid names.
ImportFormat parseImportFormat(const std::string& text);

struct ImportOptions {
  // The hand of a single-hand file (MANUS CSV, one-hand keypoint CSV); wins
  // over the file name. Two-hand files name their sides and ignore it.
  std::optional<twin::HandSide> side;
  // Hz: the frame rate of a keypoint CSV indexed by `frame` (required there);
  // for EgoDex it replaces the nominal 30 Hz. 0: unset.
  double fps = 0;
  // 0-1: an EgoDex keypoint whose /confidences value is below this does not
  // steer the hand: it holds its last confident position relative to the
  // wrist joint (docs/log-format.md, "EgoDex").
  double min_confidence = 0.5;
  // npy: the member of a .npz to read ("keypoints_3d"); "" takes a .npz's
  // only array. Ignored (with a warning) for a .npy.
  std::string array;
  // npy: the frame the keypoints are in: "wrist" (wrist-relative, no
  // placement), "camera" (OpenCV axes) or "headset" (OpenXR view axes).
  std::string frame = "wrist";
  // pose-csv: the axes the poses are written in: "unity" (left-handed, y up,
  // z forward), "openxr" (y up, -z forward) or "ros" (x forward, y left, z up).
  std::string convention = "openxr";
  // pose-csv: which columns hold what (docs/log-format.md, "Pose CSV");
  // "": the default header names.
  std::string columns;
  // pose-csv: the unit of the time column: "s", "ms", "us" or "ticks" (100 ns).
  std::string time_units = "s";
  // aria-mps: the MPS closed-loop trajectory CSV; "": found beside the hand
  // tracking file (../slam/closed_loop_trajectory.csv or in its folder).
  std::string trajectory;
  // rosbag2: the topic map (topic_map.h); "": the defaults the bag's topics give.
  std::string topic_map;
  // s: egodex is read in a child process, stopped after this long (a crafted
  // file can hang HDF5 1.10.8; docs/fuzzing.md); 0: read in this process.
  double reader_timeout_s = 30;
};

// Metadata keys an importer states its assumptions under: "assumed.frames",
// "assumed.units", "assumed.time", "assumed.conventions", ...
inline constexpr const char* kAssumedPrefix = "assumed.";
// (topic, text) of every "assumed.<topic>" key of the metadata, in key
// order: what the importer that made the log assumed (a native log written
// by `egotwin import` keeps them).
inline std::vector<std::pair<std::string, std::string>> statedAssumptions(const LogMetadata& meta) {
  std::vector<std::pair<std::string, std::string>> out;
  const std::string prefix = kAssumedPrefix;
  for (auto it = meta.extra.lower_bound(prefix); it != meta.extra.end() && it->first.rfind(prefix, 0) == 0; ++it)
    out.emplace_back(it->first.substr(prefix.size()), it->second);
  return out;
}

// The side a file name states, case-insensitively, just before the
// extension: "_L" / "_R" (or "-L" / "-R"), or "left" / "right" as a word of
// its own ("glove-left.csv", "take3_R.csv", "gloveLeft.csv"; not
// "upright.csv"). nullopt when it states none.
std::optional<twin::HandSide> sideFromFileName(const std::string& path);

// Reads `path` as `format`. Throws LogError (file, line where there is one,
// what was expected) for a file that cannot be read as given, including a
// single-hand file whose side neither the options nor its name give;
// std::invalid_argument for bad options (fps < 0, min_confidence outside
// [0, 1]). Fills `report` (when
// given) with per-stream sample counts and the warnings. The log's `file` is
// `path`.
TeleopLog importLog(const std::string& path, ImportFormat format, const ImportOptions& options = {},
                    LogReadReport* report = nullptr);

}  // namespace egotwin::replay
