// The egotwin command line: one small function per command, reached
// through a table.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <algorithm>
#include <filesystem>
#include <optional>
#include <sstream>
#include <functional>
#include <iostream>
#include <memory>

#include <signal.h>
#include <sys/resource.h>
#include <unistd.h>

#include "replay/log/assets.h"
#include "replay/commands/commands.h"
#include "replay/server/server.h"
#include "replay/report/inspect.h"
#include "replay/log/rosbag.h"
#include "replay/report/inspect_log.h"
#include "replay/cli/cli_options.h"
#include "replay/cli/dataset_merge_command.h"
#include "replay/cli/serve_command.h"
#include "replay/cli/slurm_script_command.h"
#include "replay/cli/model_commands.h"
#include "replay/log/log_input.h"
#if EGOTWIN_HAVE_EGL
#include "render/egl_context.h"
#endif
#include "twin/task_scene.h"
#include "replay/log/synthetic_operator.h"
#include "replay/pipeline/map_sample.h"
#include "twin/atomic_file.h"
#include "replay/pipeline/robot_loading.h"
#include "retarget/hand_map.h"
#include "retarget/manus.h"
#include "twin/bullet_world.h"
#include "twin/collision_audit.h"

namespace fs = std::filesystem;
using egotwin::replay::RobotRequest;

namespace {

using egotwin::cli::addChoiceOption;
using egotwin::cli::addModelOptions;
using egotwin::cli::addModelSourceOption;

struct DemoArgs {
  std::string out = "egotwin-demo";
  std::vector<std::string> model_path;
  std::optional<egotwin::twin::ModelSource> model_source;
};

// Loads both presets, reports them as `inspect` does, and holds each in the
// Bullet world for a second of simulated time under PD control.
int demoPresets(const DemoArgs& a) {
  for (const std::string preset : {"r1pro_tesollo", "r1pro_inspire"}) {
    RobotRequest request;
    request.robot = preset;
    request.model_path = a.model_path;
    request.model_source = a.model_source;
    const auto model = egotwin::replay::loadRobot(request);
    const auto report = egotwin::replay::inspectReport(*model);
    std::cout << egotwin::replay::inspectText(report);

    egotwin::twin::World world(model);
    const Eigen::VectorXd q0 = model->neutralConfiguration();
    for (int i = 0; i < 100; ++i) world.control(q0);
    const double drift = (world.state().q - q0).cwiseAbs().maxCoeff();
    std::cout << "  held the neutral pose for " << world.time() << " s at "
              << world.options().physics_hz << " Hz: largest joint error " << drift << "\n";

    const fs::path path = fs::path(a.out) / (preset + ".inspect.json");
    egotwin::twin::writeFileAtomically(path.string(), report.dump(2) + "\n");
    std::cout << "  wrote " << path.string() << "\n";
  }
  return 0;
}

struct MapArgs {
  std::string mapping;
  std::string side;
  std::vector<double> values;
  RobotRequest robot;
  bool json = false;
};

// One sample through a hand map, on the robot the map names (or --robot).
int runMap(const MapArgs& a) {
  namespace rt = egotwin::retarget;
  const std::string maps_dir = egotwin::replay::findAssetsDir() + "/maps";
  const rt::HandMapConfig config = rt::loadHandMap(rt::resolveHandMap(a.mapping, maps_dir));
  RobotRequest request = a.robot;
  if (request.robot.empty()) request.robot = config.robot;
  if (request.robot.empty())
    throw std::runtime_error(config.file + ": the map names no robot; give --robot");
  if (a.values.size() != 20) {
    std::string hint = config.input == rt::HandMapInput::kManus
                           ? " (Manus ergonomics in enum order, degrees"
                           : " (keypoint angles in DG-5F joint order, radians";
    hint += a.values.size() == 19 ? "; some glove publishers drop IndexSpread)" : ")";
    throw std::runtime_error("--values: expected 20 values, got " + std::to_string(a.values.size()) + hint);
  }
  const rt::HandMap map(config, egotwin::replay::loadRobot(request), egotwin::twin::parseHandSide(a.side));
  rt::HandTargets targets = map.initialTargets();
  map.map(a.values.data(), static_cast<int>(a.values.size()), targets);
  if (!targets.valid) throw std::runtime_error("--values: " + targets.problem);
  const auto report = egotwin::replay::mapSampleReport(map, targets);
  std::cout << (a.json ? report.dump(2) + "\n" : egotwin::replay::mapSampleText(report));
  return 0;
}

// A progress line on stderr when it is a terminal.
class Progress {
 public:
  Progress(std::string what, std::size_t total) : what_(std::move(what)), total_(total), tty_(isatty(2)) {}
  void update(std::size_t done) {
    if (!tty_ || total_ == 0) return;
    const int pct = static_cast<int>(100 * done / total_);
    if (pct == last_) return;
    last_ = pct;
    std::fprintf(stderr, "\r%s %3d%% (%zu/%zu)", what_.c_str(), pct, done, total_);
    if (done == total_) std::fprintf(stderr, "\n");
  }
  const std::string& what() const { return what_; }

 private:
  std::string what_;
  std::size_t total_;
  bool tty_;
  int last_ = -1;
};

// The command functions' hooks for a terminal: text on stdout, warnings on
// stderr, a progress line per stage.
egotwin::replay::CommandHooks cliHooks() {
  egotwin::replay::CommandHooks hooks;
  hooks.out = &std::cout;
  hooks.warnings = &std::cerr;
  auto progress = std::make_shared<std::optional<Progress>>();
  hooks.progress = [progress](const std::string& what, std::size_t done, std::size_t total) {
    if (!*progress || (*progress)->what() != what) progress->emplace(what, total);
    (*progress)->update(done);
  };
  return hooks;
}

using LogArgs = egotwin::replay::LogSource;
void addLogOptions(CLI::App* cmd, LogArgs& a) {
  cmd->add_option("log", a.log,
                  "the log: native .jsonl or .csv (docs/log-format.md), a ROS 2 bag (folder, .mcap or .db3), or a "
                  "file --from reads")
      ->required();
  cmd->add_option("--from", a.from,
                  "the log's format: native, manus-csv, egodex, keypoints-csv, npy, pose-csv, aria-mps, rosbag2 "
                  "(default: by extension and first line)")
      ->check(CLI::IsMember(
          {"native", "manus-csv", "egodex", "keypoints-csv", "npy", "pose-csv", "aria-mps", "rosbag2"}));
  cmd->add_option("--side", a.side, "the hand of a one-hand file (default: a _L/_R or left/right file-name suffix)")
      ->check(CLI::IsMember({"left", "right"}));
  cmd->add_option("--fps", a.fps, "frame rate of a keypoint CSV indexed by frame, or of a NumPy array (Hz)");
  cmd->add_option("--array", a.array, "npy: the array of a .npz to read (default: its only one)");
  cmd->add_option("--frame", a.frame, "npy: the keypoints' frame: wrist (default), camera (OpenCV axes) or headset "
                                      "(OpenXR view axes)")
      ->check(CLI::IsMember({"wrist", "camera", "headset"}));
  cmd->add_option("--convention", a.convention, "pose-csv: the poses' axes: unity, openxr (default) or ros")
      ->check(CLI::IsMember({"unity", "openxr", "ros"}));
  cmd->add_option("--columns", a.columns,
                  "pose-csv: the column map, 't=COL;headset=X,Y,Z,QX,QY,QZ,QW;left=...;right=...', COL a header "
                  "name or a 0-based index (indexes: a file without a header)");
  cmd->add_option("--time-units", a.time_units, "pose-csv: the time column's unit: s (default), ms, us or ticks (100 ns)")
      ->check(CLI::IsMember({"s", "ms", "us", "ticks"}));
  cmd->add_option("--trajectory", a.trajectory,
                  "aria-mps: the MPS closed_loop_trajectory.csv (default: ../slam/ or beside the hand tracking file)");
  cmd->add_option("--topic-map", a.topic_map,
                  "rosbag2: the YAML that says which topic holds the robot's joints, the headset, the controllers "
                  "and the gloves (default: /joint_states and the MANUS glove topics)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--calibration-overlay", a.calibration_overlay,
                  "an operator calibration from `egotwin calibrate`: the glove values corrected by its bias")
      ->check(CLI::ExistingFile);
}

using ReplayArgs = egotwin::replay::ReplayCommand;
using RenderArgs = egotwin::replay::RenderCommand;
using ExportArgs = egotwin::replay::ExportCommand;
using AuditArgs = egotwin::replay::AuditCommand;

int runReplay(const ReplayArgs& a) {
  egotwin::replay::runReplayCommand(a, cliHooks());
  return 0;
}

int runRender(const RenderArgs& a) {
  egotwin::replay::runRenderCommand(a, cliHooks());
  return 0;
}

int runExport(const ExportArgs& a) {
  egotwin::replay::runExportCommand(a, cliHooks());
  return 0;
}

int runAudit(const AuditArgs& a) {
  egotwin::replay::runAuditCommand(a, cliHooks());
  return 0;
}

struct SynthArgs {
  std::string scenario = "hand-exercise";
  double duration = 0;
  unsigned seed = 1;
  bool keypoints = false;
  std::string out;
  std::string shipped;  // a folder: write every shipped sample log into it
  double bias_gain = 0, bias_offset_deg = 0;
  bool calibration_segment = false;
};

int runSynth(const SynthArgs& a) {
  namespace rp = egotwin::replay;
  if (!a.shipped.empty()) {
    fs::create_directories(a.shipped);
    for (const auto& [name, options] : rp::shippedSampleLogs()) {
      const std::string path = (fs::path(a.shipped) / name).string();
      rp::writeLog(rp::synthesizeLog(options), path);
      std::cout << "wrote " << path << "\n";
    }
    return 0;
  }
  if (a.out.empty()) throw CLI::RequiredError("--out or --shipped");
  rp::SynthOptions o;
  o.scenario = rp::parseSynthScenario(a.scenario);
  o.duration_s = a.duration;
  o.seed = a.seed;
  o.keypoints = a.keypoints;
  o.bias_gain = a.bias_gain;
  o.bias_offset_deg = a.bias_offset_deg;
  o.calibration_segment = a.calibration_segment;
  const rp::TeleopLog log = rp::synthesizeLog(o);
  rp::writeLog(log, a.out);
  std::cout << "wrote " << a.out << ": " << rp::toString(o.scenario) << ", " << log.glove[0].size()
            << " glove samples per hand, " << log.subtasks.size() << " subtasks (synthetic)\n";
  return 0;
}

// The demo: both presets held in the Bullet world, then the bundled hand
// exercise replayed on the DG-5F robot and audited under two maps.
int runDemo(const DemoArgs& a) {
  demoPresets(a);
  const std::string log = egotwin::replay::findAssetsDir() + "/logs/synthetic_hand_exercise.jsonl";
  ReplayArgs replay;
  replay.log.log = log;
  replay.robot.robot = "r1pro_tesollo";
  replay.robot.model_path = a.model_path;
  replay.robot.model_source = a.model_source;
  replay.out = (fs::path(a.out) / "replay").string();
  runReplay(replay);
  AuditArgs audit;
  audit.log.log = log;
  audit.robot = replay.robot;
  audit.mappings = "manus_dg5f_egopi,manus_dg5f_tesollo";
  audit.out = (fs::path(a.out) / "audit").string();
  runAudit(audit);
#if EGOTWIN_HAVE_EGL
  std::string why;
  if (egotwin::render::eglAvailable(&why)) {
    RenderArgs render;
    render.replay.log.log = egotwin::replay::findAssetsDir() + "/logs/synthetic_tomato_sorting.jsonl";
    render.replay.robot = replay.robot;
    render.replay.out = (fs::path(a.out) / "render").string();
    render.duration = 3;
    render.human = true;
    runRender(render);
    ExportArgs dataset;
    dataset.logs = {render.replay.log.log};
    dataset.replay.robot = replay.robot;
    dataset.out = (fs::path(a.out) / "dataset").string();
    dataset.embodiment = egotwin::replay::EmbodimentChoice::kBoth;
    dataset.duration = 2;
    dataset.fps = 10;
    runExport(dataset);
  } else {
    std::cout << "demo: no rendering here (" << why << ")\n";
  }
#endif
  std::cout << "demo outputs are under " << a.out << "/\n";
  return 0;
}

struct AllowedPairsArgs {
  RobotRequest robot;
  int samples = 1000;
  unsigned seed = 1;
  std::string out;
};

// Samples the hands for pairs in contact in every pose: the candidates for
// a robot config's allowed-pairs file, written for review.
int runAllowedPairs(const AllowedPairsArgs& a) {
  const auto model = egotwin::replay::loadRobot(a.robot);
  const auto pairs = egotwin::twin::alwaysTouchingPairs(model, a.samples, a.seed);
  const std::string header =
      "Link pairs of " + model->name + "'s hands in contact in all " + std::to_string(a.samples) +
      " sampled hand poses\n(uniform in the joint limits, seed " + std::to_string(a.seed) +
      "; egotwin allowed-pairs). The collision audit\nleaves these out; review before committing.";
  egotwin::twin::writeFileAtomically(a.out, egotwin::twin::allowedPairsYaml(pairs, header));
  std::cout << pairs.size() << " pair(s) in contact in every sampled pose; wrote " << a.out << "\n";
  return 0;
}

struct ImportArgs {
  LogArgs log;
  std::string out;
};

int runImport(const ImportArgs& a) {
  egotwin::replay::LogReadReport report;
  const auto log = a.log.open(&report);
  for (const auto& w : report.warnings) std::cerr << "egotwin: warning: " << w << "\n";
  egotwin::replay::writeLog(log, a.out);
  std::size_t samples = log.headset.size() + log.subtasks.size();
  for (int s = 0; s < 2; ++s) samples += log.glove[s].size() + log.controller[s].size() + log.keypoints[s].size();
  samples += log.headset.size() + log.robot_state.samples.size();
  std::cout << "imported " << samples << " samples from " << a.log.log << " into " << a.out << "\n";
  for (const auto& [topic, text] : egotwin::replay::statedAssumptions(log.meta))
    std::cout << "  assumed " << topic << ": " << text << "\n";
  return 0;
}

struct InspectLogArgs {
  LogArgs log;
  bool json = false;
};

// Reads (or imports) the log and reports it; writes nothing.
int runInspectLog(const InspectLogArgs& a) {
  egotwin::replay::LogReadReport read;
  const auto format = egotwin::replay::logFormatOf(a.log.log, a.log.from);
  // A bag's topics are listed even when no stream can be imported from
  // them yet: they are what a topic map is written from.
  nlohmann::json topics;
  if (format == egotwin::replay::ImportFormat::kRosbag2) {
    const egotwin::replay::RosBag bag(a.log.log);
    topics = egotwin::replay::bagTopicsReport(bag);
  }
  egotwin::replay::TeleopLog log;
  try {
    log = a.log.open(&read);
  } catch (const egotwin::replay::LogError&) {
    if (!topics.is_null()) std::cout << (a.json ? topics.dump(2) + "\n" : egotwin::replay::bagTopicsText(topics));
    throw;
  }
  auto report =
      egotwin::replay::inspectLogReport(log, read, format ? egotwin::replay::toString(*format) : "native");
  if (!topics.is_null()) report["bag_topics"] = topics;
  std::cout << (a.json ? report.dump(2) + "\n" : egotwin::replay::inspectLogText(report));
  return 0;
}

// Every subcommand's arguments, filled by parsing; `command` runs the one given.
struct Invocation {
  DemoArgs demo;
  MapArgs map;
  ReplayArgs replay;
  RenderArgs render;
  ExportArgs export_args;
  AuditArgs audit;
  SynthArgs synth;
  AllowedPairsArgs allowed;
  ImportArgs import;
  InspectLogArgs inspect_log;
  egotwin::replay::CalibrateCommand calibrate;
  std::function<int()> command;
};

void addDemoCommand(CLI::App& app, Invocation& inv) {
  DemoArgs& demo = inv.demo;
  auto* demo_cmd = app.add_subcommand("demo", "load both presets and simulate them, replay, audit, render and export bundled logs, write under --out");
  demo_cmd->add_option("--out", demo.out, "output folder")->capture_default_str();
  demo_cmd->add_option("--model-path", demo.model_path, "folder searched for package:// files (repeatable)");
  addModelSourceOption(demo_cmd, demo.model_source);
  demo_cmd->callback([&inv] { inv.command = [&inv] { return runDemo(inv.demo); }; });
}

void addMapCommand(CLI::App& app, Invocation& inv) {
  MapArgs& map = inv.map;
  auto* map_cmd = app.add_subcommand("map", "map one hand sample through a hand map and print the robot joint targets");
  map_cmd->add_option("--mapping", map.mapping,
                      "hand map preset (manus_dg5f_egopi, manus_dg5f_tesollo, hamer_dg5f_egopi, manus_inspire) "
                      "or a hand map file")
      ->required();
  map_cmd->add_option("--side", map.side, "which hand")->required()->check(CLI::IsMember({"left", "right"}));
  map_cmd->add_option("--values", map.values,
                      "the 20 input values, comma-separated: Manus ergonomics in enum order (deg) or keypoint "
                      "angles (rad), as the map's input says")
      ->required()
      ->delimiter(',');
  map_cmd->add_option("--robot", map.robot.robot, "robot preset or config (default: the one the map names)");
  map_cmd->add_flag("--json", map.json, "print the result as JSON");
  addModelSourceOption(map_cmd, map.robot.model_source);
  map_cmd->callback([&inv] { inv.command = [&inv] { return runMap(inv.map); }; });
}

void addReplayCommand(CLI::App& app, Invocation& inv) {
  ReplayArgs& replay = inv.replay;
  auto* replay_cmd = app.add_subcommand(
      "replay", "replay a teleop log through the hand maps and arm IK into the Bullet twin under PD control");
  addLogOptions(replay_cmd, replay.log);
  replay_cmd->add_option("--robot", replay.robot.robot, "robot preset or config (default: the log's robot, else r1pro_tesollo)");
  replay_cmd->add_option("--mapping", replay.mapping,
                         "hand map preset or file for both hands (default: the robot's: manus_dg5f_egopi on a DG-5F, "
                         "manus_inspire on an Inspire; keypoint logs use hamer_dg5f_egopi)");
  addChoiceOption<egotwin::replay::Hands>(replay_cmd, "--hands", replay.hands, "which hands to map (default: both)");
  replay_cmd->add_option("--calibration", replay.calibration,
                         "wrist calibration file (default: assets/calibration/quest_r1pro.yaml)");
  replay_cmd->add_option("--rate", replay.rate, "frame rate of the replay clock (Hz)")->capture_default_str();
  replay_cmd->add_flag("--no-physics", replay.no_physics, "kinematic replay: the achieved q is the target");
  replay_cmd->add_flag("--repair", replay.repair,
                       "each frame's hand targets repaired to the nearest pose within the limits with no pair overlapping "
                       "(docs/repair.md) before the twin follows them");
  replay_cmd->add_option("--solver-iterations", replay.solver_iterations,
                         "the Bullet solver's sweeps per 1 kHz step, at most (fewer once converged)")
      ->capture_default_str();
  replay_cmd->add_flag("--no-limit-rows", replay.no_limit_rows,
                       "joint limits by the hard stop after each step only, no Bullet limit rows (faster)");
  replay_cmd->add_flag("--no-self-contact", replay.no_self_contact,
                       "the hands' links pass through each other in the Bullet world");
  replay_cmd->add_option("--out", replay.out, "output folder")->required();
  replay_cmd->add_option("--mcap", replay.mcap,
                         "also write the run as an MCAP file Foxglove opens: the URDF, every link's transform and the "
                         "joint states per frame (docs/foxglove.md)");
  addModelOptions(replay_cmd, replay.robot);
  replay_cmd->callback([&inv] { inv.command = [&inv] { return runReplay(inv.replay); }; });
}

void addRenderCommand(CLI::App& app, Invocation& inv) {
  RenderArgs& render = inv.render;
  auto* render_cmd = app.add_subcommand(
      "render", "replay a log and render the robot's cameras headless (EGL): colour, depth, segmentation, "
                "finger skeletons, MP4s");
  addLogOptions(render_cmd, render.replay.log);
  render_cmd->add_option("--robot", render.replay.robot.robot,
                         "robot preset or config (default: the log's robot, else r1pro_tesollo)");
  render_cmd->add_option("--mapping", render.replay.mapping, "hand map preset or file (default: the robot's)");
  render_cmd->add_option("--calibration", render.replay.calibration,
                         "wrist calibration file (default: assets/calibration/quest_r1pro.yaml)");
  render_cmd->add_option("--scene", render.scene,
                         "task scene: a name in assets/scenes (tomato_sorting, boxing, packaging), a scene file, "
                         "auto (the log's task, if a scene has its name) or none")
      ->capture_default_str();
  render_cmd->add_option("--cameras", render.cameras,
                         "cameras to render, comma-separated (default: all the robot config names: ego, "
                         "left_wrist, right_wrist)");
  addChoiceOption<egotwin::replay::Overlay>(render_cmd, "--overlay", render.overlay,
                                            "skeleton (the finger skeletons, the default) or none");
  render_cmd->add_option("--every", render.every, "render every N-th frame of the replay clock (N >= 1)")
      ->capture_default_str();
  render_cmd->add_flag("--human", render.human,
                       "also render the human embodiment: the human hand model (glove angles at the controller's "
                       "wrist pose, or the log's keypoints) without the robot, from the same cameras");
  render_cmd->add_option("--lod", render.lod,
                         "draw meshes simplified to this fraction of their triangles, 0.01 to 1 (1: full meshes)")
      ->capture_default_str();
  render_cmd->add_option("--duration", render.duration, "render only the log's first S seconds (0: all)");
  render_cmd->add_flag("--no-video", render.no_video, "no MP4s");
  addChoiceOption<egotwin::replay::VideoCodecChoice>(render_cmd, "--video-codec", render.video_codec,
                                                     "auto (AV1 where FFmpeg has libsvtav1, else H.264), av1 or h264");
  render_cmd->add_flag("--no-images", render.no_images, "no per-frame PNGs");
  render_cmd->add_option("--rate", render.replay.rate, "frame rate of the replay clock (Hz)")->capture_default_str();
  render_cmd->add_flag("--no-physics", render.replay.no_physics, "kinematic replay: the achieved q is the target");
  render_cmd->add_flag("--repair", render.replay.repair,
                       "each frame's hand targets repaired to the nearest pose within the limits with no pair overlapping "
                       "(docs/repair.md) before the twin follows them");
  render_cmd->add_option("--out", render.replay.out, "output folder")->required();
  render_cmd->add_option("--mcap", render.replay.mcap, "also write the run as an MCAP file Foxglove opens: the "
                         "robot per frame and each rendered camera image as JPEG (docs/foxglove.md)");
  addModelOptions(render_cmd, render.replay.robot);
  render_cmd->callback([&inv] { inv.command = [&inv] { return runRender(inv.render); }; });
}

void addExportCommand(CLI::App& app, Invocation& inv) {
  ExportArgs& export_args = inv.export_args;
  auto* export_cmd = app.add_subcommand(
      "export", "replay logs and write a training dataset: LeRobot v3.0 or v2.1 or ALOHA-style HDF5, the robot twin "
                "and/or the human view per log (docs/datasets.md); or one shard of it (docs/scale-out.md)");
  export_cmd->add_option("logs", export_args.logs, "the logs, one or more episodes each, in dataset order");
  export_cmd->add_option("--manifest", export_args.manifest,
                         "instead of the logs: a text file naming them, one per line, relative to the current folder "
                         "or absolute, each optionally followed by its task");
  export_cmd->add_option("--shard", export_args.shard,
                         "I/N: write shard I of N (LeRobot v3.0), its contiguous run of the logs, for `egotwin merge` "
                         "to join");
  export_cmd->add_option("--robot", export_args.replay.robot.robot,
                         "robot preset or config (default: the first log's robot, else r1pro_tesollo)");
  addChoiceOption<egotwin::replay::DatasetFormat>(export_cmd, "--format", export_args.format,
                                                  "lerobot (LeRobot v3.0, the default), lerobot-v2.1 or aloha "
                                                  "(ALOHA-style HDF5)");
  export_cmd->add_option("--out", export_args.out, "the dataset folder (resumed when it holds this export)")->required();
  export_cmd->add_option("--fps", export_args.fps, "dataset frame rate (Hz), at most the replay clock's")
      ->capture_default_str();
  export_cmd->add_option("--cameras", export_args.cameras,
                         "cameras, comma-separated (default: all the robot config names: ego, left_wrist, right_wrist)");
  addChoiceOption<egotwin::replay::EmbodimentChoice>(
      export_cmd, "--embodiment", export_args.embodiment,
      "robot (the twin, the default), human (the human hand model, black wrist views) or both, paired");
  export_cmd->add_option("--mapping", export_args.replay.mapping, "hand map preset or file (default: the robot's)");
  export_cmd->add_option("--calibration", export_args.replay.calibration,
                         "wrist calibration file (default: assets/calibration/quest_r1pro.yaml)");
  export_cmd->add_option("--scene", export_args.scene, "task scene: a name, a file, auto (the log's task) or none")
      ->capture_default_str();
  addChoiceOption<egotwin::replay::Overlay>(export_cmd, "--overlay", export_args.overlay,
                                            "skeleton (the finger skeletons, the default) or none");
  addChoiceOption<egotwin::replay::VideoCodecChoice>(export_cmd, "--video-codec", export_args.video_codec,
                                                     "auto (AV1 as LeRobot encodes; else H.264), av1 or h264");
  export_cmd->add_option("--lod", export_args.lod, "draw meshes simplified to this fraction of their triangles, 0.01 to 1")
      ->capture_default_str();
  export_cmd->add_option("--duration", export_args.duration, "export only each log's first S seconds (0: all)");
  export_cmd->add_option("--rate", export_args.replay.rate, "frame rate of the replay clock (Hz)")->capture_default_str();
  export_cmd->add_flag("--no-physics", export_args.replay.no_physics, "kinematic replay: the achieved q is the target");
  export_cmd->add_flag("--repair", export_args.replay.repair,
                       "each frame's hand targets repaired to the nearest pose within the limits with no pair overlapping "
                       "(docs/repair.md) before the twin follows them");
  export_cmd->add_option("--calibration-overlay", export_args.replay.log.calibration_overlay,
                         "an operator calibration from `egotwin calibrate`, applied to every log's glove values")
      ->check(CLI::ExistingFile);
  addModelOptions(export_cmd, export_args.replay.robot);
  export_cmd->callback([&inv] { inv.command = [&inv] { return runExport(inv.export_args); }; });
}

void addAuditCommand(CLI::App& app, Invocation& inv) {
  AuditArgs& audit = inv.audit;
  auto* audit_cmd = app.add_subcommand(
      "audit", "check every mapped hand pose of a log for self-collision and joint limits, per mapping and link pair");
  addLogOptions(audit_cmd, audit.log);
  audit_cmd->add_option("--robot", audit.robot.robot, "robot preset or config (default: the log's robot, else r1pro_tesollo)");
  audit_cmd->add_option("--mapping", audit.mappings,
                        "hand maps to compare, comma-separated presets or files (default: the robot's)");
  addChoiceOption<egotwin::replay::Hands>(audit_cmd, "--hands", audit.hands, "which hands to audit (default: both)");
  audit_cmd->add_option("--calibration", audit.calibration,
                        "wrist calibration file (default: assets/calibration/quest_r1pro.yaml)");
  audit_cmd->add_option("--rate", audit.rate, "frame rate of the audit clock (Hz)")->capture_default_str();
  audit_cmd->add_option("--out", audit.out, "output folder")->required();
  audit_cmd->add_option("--mcap", audit.mcap,
                        "also write the audit as an MCAP file Foxglove opens: the robot in the audited poses, each "
                        "contact as a red marker sized by its depth, and the per-frame figures (docs/foxglove.md)");
  audit_cmd->add_flag("--repair", audit.repair,
                      "also repair each mapped pose to the nearest one within the limits with no pair overlapping "
                      "(docs/repair.md), and report before and after");
  addModelOptions(audit_cmd, audit.robot);
  audit_cmd->callback([&inv] { inv.command = [&inv] { return runAudit(inv.audit); }; });
}

void addSynthCommand(CLI::App& app, Invocation& inv) {
  SynthArgs& synth = inv.synth;
  auto* synth_cmd = app.add_subcommand(
      "synth-log", "write a synthetic teleop log: a hand exercise or one of the paper's three tasks, with noise, "
                   "dropouts and jitter");
  synth_cmd->add_option("--scenario", synth.scenario, "hand-exercise, tomato-sorting, boxing or packaging")
      ->check(CLI::IsMember({"hand-exercise", "tomato-sorting", "boxing", "packaging"}))
      ->capture_default_str();
  synth_cmd->add_option("--duration", synth.duration, "seconds (default: the scenario's natural length)");
  synth_cmd->add_option("--seed", synth.seed, "random seed")->capture_default_str();
  synth_cmd->add_flag("--keypoints", synth.keypoints, "also write 21 keypoints per hand");
  synth_cmd->add_option("--out", synth.out, "the log to write (.jsonl or .csv)");
  synth_cmd->add_option("--bias-gain", synth.bias_gain,
                        "an operator's glove bias: each value read with a gain in 1 +- this (drawn from the seed)")
      ->check(CLI::Range(0.0, 0.5));
  synth_cmd->add_option("--bias-offset-deg", synth.bias_offset_deg,
                        "an operator's glove bias: each value read with an offset in +- this (deg, from the seed)")
      ->check(CLI::Range(0.0, 30.0));
  synth_cmd->add_flag("--calibration-segment", synth.calibration_segment,
                      "start with a calibration segment: each calibration pose twice, held 2.5 s, labelled "
                      "'calibrate: <pose>' (for egotwin calibrate)");
  synth_cmd->add_option("--shipped", synth.shipped, "write the sample logs shipped in assets/logs/ into this folder");
  synth_cmd->callback([&inv] { inv.command = [&inv] { return runSynth(inv.synth); }; });
}

void addAllowedPairsCommand(CLI::App& app, Invocation& inv) {
  AllowedPairsArgs& allowed = inv.allowed;
  auto* allowed_cmd = app.add_subcommand(
      "allowed-pairs", "sample a robot's hands for link pairs in contact in every pose, and write them for review");
  allowed_cmd->add_option("--robot", allowed.robot.robot, "robot preset or config")->required();
  allowed_cmd->add_option("--samples", allowed.samples, "hand poses to sample")->capture_default_str();
  allowed_cmd->add_option("--seed", allowed.seed, "random seed")->capture_default_str();
  allowed_cmd->add_option("--out", allowed.out, "the allowed-pairs file to write (YAML)")->required();
  addModelOptions(allowed_cmd, allowed.robot);
  allowed_cmd->callback([&inv] { inv.command = [&inv] { return runAllowedPairs(inv.allowed); }; });
}

void addCalibrateCommand(CLI::App& app, Invocation& inv) {
  egotwin::replay::CalibrateCommand& cal = inv.calibrate;
  auto* cmd = app.add_subcommand(
      "calibrate", "fit one operator's glove bias (a gain and an offset per value) from the calibration poses in a "
                   "log, against their robot targets, and write it as an overlay for --calibration-overlay "
                   "(docs/repair.md)");
  addLogOptions(cmd, cal.log);
  cmd->add_option("--robot", cal.robot.robot, "robot preset or config (default: the log's robot, else r1pro_tesollo)");
  cmd->add_option("--mapping", cal.mapping, "hand map preset or file (default: the robot's)");
  cmd->add_option("--pose", cal.poses,
                  "a calibration pose's hold as NAME=T0:T1 (s), repeatable; NAME one of: open hand, fist, pinch thumb "
                  "to index|middle|ring|little, spread fingers (default: the log's subtasks of those labels)");
  cmd->add_option("--out", cal.out, "the overlay YAML to write")->required();
  addModelOptions(cmd, cal.robot);
  cmd->callback([&inv] {
    inv.command = [&inv] {
      egotwin::replay::runCalibrateCommand(inv.calibrate, cliHooks());
      return 0;
    };
  });
}

void addImportCommand(CLI::App& app, Invocation& inv) {
  ImportArgs& import = inv.import;
  auto* import_cmd = app.add_subcommand("import", "convert a MANUS Core CSV, EgoDex HDF5, keypoints CSV, NumPy keypoint array, XR pose CSV or Aria MPS hand tracking into a native log");
  addLogOptions(import_cmd, import.log);
  import_cmd->add_option("--out", import.out, "the native log to write (.jsonl or .csv)")->required();
  import_cmd->callback([&inv] { inv.command = [&inv] { return runImport(inv.import); }; });
}

void addInspectLogCommand(CLI::App& app, Invocation& inv) {
  InspectLogArgs& inspect = inv.inspect_log;
  auto* cmd = app.add_subcommand("inspect-log", "report a log's streams, rates, gaps, durations and the importer's "
                                                "assumptions, writing nothing");
  addLogOptions(cmd, inspect.log);
  cmd->add_flag("--json", inspect.json, "print the report as JSON");
  cmd->callback([&inv] { inv.command = [&inv] { return runInspectLog(inv.inspect_log); }; });
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"egotwin: a digital twin of the Galaxea R1 Pro with dexterous hands, for teleoperation data"};
  app.require_subcommand(1);
  Invocation inv;

  egotwin::cli::addInspectCommand(app, inv.command);
  egotwin::cli::addFkCommand(app, inv.command);
  addDemoCommand(app, inv);
  addMapCommand(app, inv);
  addReplayCommand(app, inv);
  addRenderCommand(app, inv);
  addExportCommand(app, inv);
  egotwin::cli::addMergeCommand(app, inv.command);
  egotwin::cli::addSlurmScriptCommand(app, inv.command);
  addAuditCommand(app, inv);
  addSynthCommand(app, inv);
  addAllowedPairsCommand(app, inv);
  addCalibrateCommand(app, inv);
  addImportCommand(app, inv);
  addInspectLogCommand(app, inv);
  egotwin::cli::addServeCommand(app, inv.command);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return inv.command();
  } catch (const egotwin::replay::OptionError& e) {
    std::string flag = e.option();
    std::replace(flag.begin(), flag.end(), '_', '-');
    std::cerr << "egotwin: error: --" << flag << ": " << e.reason() << "\n";
    return 1;
  } catch (const std::exception& e) {
    std::cerr << "egotwin: error: " << e.what() << "\n";
    return 1;
  }
}
