// The batch commands (replay, audit, render, export) as plain functions of
// an options struct, shared by the command line and the server.
//
// Ports: in  a command's options (log paths, robot, mapping, output folder),
//            CommandHooks (where text and warnings go, progress, cancel);
//        out the command's files in its output folder and a JSON summary;
//            the same text lines the CLI prints, on hooks.out.
// Called by replay/main.cc (`egotwin replay|audit|render|export`) and by
// the server's job workers (replay/server/jobs.cc).
#pragma once

#include <cstddef>
#include <functional>
#include <ostream>
#include <stdexcept>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "replay/commands/options.h"
#include "replay/pipeline/replay_engine.h"
#include "replay/pipeline/robot_loading.h"
#include "replay/log/log_io.h"
#include "replay/log/teleop_log.h"

namespace egotwin::replay {

// Where a command's text goes and how it reports progress and learns that
// it should stop. Every member may be empty.
struct CommandHooks {
  std::ostream* out = nullptr;       // the lines the CLI prints on stdout
  std::ostream* warnings = nullptr;  // "egotwin: warning: ..." lines
  // After each unit of work: what (e.g. "replay", "export NAME"), done of total.
  std::function<void(const std::string& what, std::size_t done, std::size_t total)> progress;
  // Polled as often as progress; true makes the command throw CommandCancelled.
  std::function<bool()> cancelled;
  // Each replayed (or, in an audit, audited) frame on the robot, with the
  // pairs found overlapping where the command checks them (the audit):
  // a live view of the work, the server's Foxglove connection.
  std::function<void(const std::shared_ptr<const twin::RobotModel>& model, const ReplayFrame& frame,
                     const std::vector<twin::LinkPairDistance>* contacts)>
      frame;
};

// Thrown from inside a command whose hooks.cancelled said so.
struct CommandCancelled : std::runtime_error {
  CommandCancelled() : std::runtime_error("cancelled") {}
};

struct LogSource {
  std::string log;
  std::string from;  // native, manus-csv, egodex, keypoints-csv, npy, pose-csv, aria-mps; empty: by the file
  std::string side;  // the hand of a one-hand file
  double fps = 0;    // Hz, of a keypoint CSV indexed by frame or a NumPy array
  std::string array;               // npy: the .npz member
  std::string frame = "wrist";     // npy: wrist, camera or headset
  std::string convention = "openxr";  // pose-csv: unity, openxr or ros
  std::string columns;             // pose-csv: the column map
  std::string time_units = "s";    // pose-csv: s, ms, us or ticks
  std::string trajectory;          // aria-mps: the closed-loop trajectory CSV
  std::string topic_map;           // rosbag2: which topic holds what (docs/log-format.md)
  // An operator calibration (egotwin calibrate) applied to the glove values;
  // "": the one the log's metadata names as `calibration_overlay`, if any.
  std::string calibration_overlay;

  TeleopLog open(LogReadReport* report) const;
};

struct ReplayCommand {
  LogSource log;
  RobotRequest robot;
  std::string mapping;         // preset or file, both hands; empty: the robot's default
  Hands hands = Hands::kBoth;  // which hands to map
  std::string calibration;     // default assets/calibration/quest_r1pro.yaml
  std::string out;
  bool no_physics = false;
  bool no_self_contact = false;
  double rate = 100;  // Hz
  int solver_iterations = 100;
  bool no_limit_rows = false;
  bool repair = false;  // each frame's hand targets repaired (twin/pose_repair.h) before the twin follows them
  std::string mcap;     // also an MCAP file of the run (replay/report/replay_mcap.h); with render, its images too
};

struct AuditCommand {
  LogSource log;
  RobotRequest robot;
  std::string mappings;  // comma-separated; empty: the robot's default
  Hands hands = Hands::kBoth;
  std::string calibration;
  std::string out;
  double rate = 100;  // Hz
  bool repair = false;  // also repair each mapped pose (twin/pose_repair.h) and report before and after
  std::string mcap;     // also an MCAP file of the audit: the robot, contacts, figures (replay/report/audit_mcap.h)
};

struct RenderCommand {
  ReplayCommand replay;
  std::string scene = "auto";  // a scene name, a file, auto (the log's task) or none
  std::string cameras;         // comma-separated; empty: all
  Overlay overlay = Overlay::kSkeleton;
  int every = 10;
  bool human = false;
  bool no_video = false;
  VideoCodecChoice video_codec = VideoCodecChoice::kAuto;
  bool no_images = false;
  double lod = 1.0;
  double duration = 0;  // s, 0: the whole log
};

struct ExportCommand {
  std::vector<std::string> logs;  // or, with `manifest` set, none: the manifest's
  std::string manifest;           // replay/dataset/export_manifest.h
  ReplayCommand replay;  // its log and out unused: logs and out below
  DatasetFormat format = DatasetFormat::kLeRobot;
  std::string out;
  double fps = 30;
  std::string cameras;  // comma-separated; empty: all
  EmbodimentChoice embodiment = EmbodimentChoice::kRobot;
  std::string scene = "auto";
  Overlay overlay = Overlay::kSkeleton;
  VideoCodecChoice video_codec = VideoCodecChoice::kAuto;  // LeRobot's videos
  double lod = 1.0;
  double duration = 0;  // s per log, 0: whole logs
  std::string shard;     // "I/N": write shard I of N of the export (LeRobot v3.0), for `egotwin merge`
};

// `egotwin calibrate`: one operator's glove bias fitted from the log's
// calibration poses (replay/log/calibration_poses.h), written as an overlay.
struct CalibrateCommand {
  LogSource log;
  RobotRequest robot;
  std::string mapping;             // empty: the robot's default
  std::vector<std::string> poses;  // NAME=T0:T1; empty: the log's subtask labels
  std::string out;                 // the overlay YAML
};

// The range checks of each command's numbers (options.h), the same for the
// command line and the server's jobs; throw OptionError. Each run*Command
// checks first.
void checkOptions(const ReplayCommand& c);
void checkOptions(const AuditCommand& c);
void checkOptions(const RenderCommand& c);
void checkOptions(const ExportCommand& c);

// Each writes into its options' out folder and returns its summary
// (summary.json's or report.json's content). Render and export throw
// std::runtime_error in a build without EGL.
nlohmann::json runReplayCommand(const ReplayCommand& c, const CommandHooks& hooks = {});
// Writes the overlay; returns per hand the poses used and the fit.
nlohmann::json runCalibrateCommand(const CalibrateCommand& c, const CommandHooks& hooks = {});
// The same, each frame also to on_frame as it is made (the Python
// package); with c.out empty no files are written.
nlohmann::json runReplayCommand(const ReplayCommand& c, const CommandHooks& hooks,
                                const std::function<void(const ReplayFrame&)>& on_frame);
nlohmann::json runAuditCommand(const AuditCommand& c, const CommandHooks& hooks = {});
nlohmann::json runRenderCommand(const RenderCommand& c, const CommandHooks& hooks = {});
nlohmann::json runExportCommand(const ExportCommand& c, const CommandHooks& hooks = {});

}  // namespace egotwin::replay
