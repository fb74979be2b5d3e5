#include "replay/commands/commands.h"

#include <algorithm>
#include <array>
#include <cmath>
#include <filesystem>
#include <map>
#include <memory>
#include <optional>
#include <sstream>

#include "replay/dataset/export_manifest.h"
#include "replay/log/assets.h"
#include "replay/log/calibration_poses.h"
#include "retarget/operator_calibration.h"
#include "twin/atomic_file.h"
#include "replay/report/audit_report.h"
#include "replay/log/log_input.h"
#include "replay/pipeline/replay_engine.h"
#include "replay/report/audit_mcap.h"
#include "replay/report/foxglove_messages.h"
#include "replay/report/replay_mcap.h"
#include "replay/report/replay_report.h"
#if EGOTWIN_HAVE_EGL
#include "render/egl_context.h"
#include "render/image.h"
#include "replay/dataset/dataset_export.h"
#include "replay/dataset/render_job.h"
#endif
#include "retarget/hand_map.h"
#include "retarget/wrist_pose.h"
#include "twin/task_scene.h"

namespace egotwin::replay {

namespace fs = std::filesystem;
using twin::HandSide;

namespace {

std::ostream& textOut(const CommandHooks& h) {
  thread_local std::ostringstream discard;
  discard.str("");
  return h.out ? *h.out : discard;
}

void warn(const CommandHooks& h, const LogReadReport& report) {
  if (!h.warnings) return;
  for (const auto& w : report.warnings) *h.warnings << "egotwin: warning: " << w << "\n";
}

// Progress, then the cancel check: a cancelled command stops at the next unit.
void step(const CommandHooks& h, const std::string& what, std::size_t done, std::size_t total) {
  if (h.progress) h.progress(what, done, total);
  if (h.cancelled && h.cancelled()) throw CommandCancelled();
}

// What replay, render and export share: the log, the robot, both hand
// maps and the wrist calibration, ready for a Replay.
struct PreparedReplay {
  TeleopLog log;
  std::shared_ptr<const twin::RobotModel> model;
  std::string mapping_name;
  std::array<std::shared_ptr<const retarget::HandMap>, 2> maps;
  retarget::WristCalibration calibration;
  ReplayOptions options;
};

PreparedReplay prepareReplay(const ReplayCommand& a, const CommandHooks& hooks) {
  namespace rt = egotwin::retarget;
  PreparedReplay p;
  const std::string assets = findAssetsDir();
  LogReadReport read_report;
  p.log = a.log.open(&read_report);
  warn(hooks, read_report);
  RobotRequest request = a.robot;
  if (request.robot.empty()) request.robot = p.log.meta.robot.empty() ? "r1pro_tesollo" : p.log.meta.robot;
  p.model = loadRobot(request);
  const bool gloves = !p.log.glove[0].empty() || !p.log.glove[1].empty();
  const std::string mapping =
      !a.mapping.empty() ? a.mapping
                         : defaultHandMap(*p.model, gloves ? rt::HandMapInput::kManus : rt::HandMapInput::kKeypointAngles,
                                          assets + "/maps");
  const rt::HandMapConfig config = rt::loadHandMap(rt::resolveHandMap(mapping, assets + "/maps"));
  p.mapping_name = config.name;
  for (HandSide side : {HandSide::kLeft, HandSide::kRight})
    if (a.hands == Hands::kBoth || (a.hands == Hands::kLeft) == (side == HandSide::kLeft))
      p.maps[TeleopLog::index(side)] = std::make_shared<rt::HandMap>(config, p.model, side);
  p.calibration = rt::loadWristCalibration(a.calibration.empty() ? assets + "/calibration/quest_r1pro.yaml"
                                                                  : a.calibration);
  p.options.physics = !a.no_physics;
  p.options.hand_self_contact = !a.no_self_contact;
  p.options.solver_iterations = a.solver_iterations;
  p.options.limit_rows = !a.no_limit_rows;
  if (a.repair) p.options.repair = config.repair.value_or(twin::PoseRepairOptions{});  // the map's repair: block
  return p;
}

#if EGOTWIN_HAVE_EGL
// The scene file a --scene value names, or "" for none.
std::string resolveScene(const std::string& scene, const TeleopLog& log) {
  const std::string dir = findAssetsDir() + "/scenes";
  if (scene == "none") return "";
  if (scene == "auto") {
    const auto it = log.meta.extra.find("scenario");
    if (it == log.meta.extra.end()) return "";
    std::string name = it->second;
    std::replace(name.begin(), name.end(), '-', '_');
    return fs::exists(dir + "/" + name + ".yaml") ? dir + "/" + name + ".yaml" : "";
  }
  if (fs::exists(scene) && !fs::is_directory(scene)) return scene;
  if (fs::exists(dir + "/" + scene + ".yaml")) return dir + "/" + scene + ".yaml";
  std::string names;
  for (const auto& n : twin::sceneNames(dir)) names += (names.empty() ? "" : ", ") + n;
  throw std::invalid_argument("no scene '" + scene + "'; the shipped scenes: " + names +
                              " (or a scene file, auto, none)");
}

std::vector<std::string> splitCameras(const std::string& list) {
  std::vector<std::string> out;
  std::stringstream in(list);
  for (std::string c; std::getline(in, c, ',');)
    if (!c.empty()) out.push_back(c);
  return out;
}
#endif

}  // namespace

void checkOptions(const ReplayCommand& c) {
  checkRate(c.rate);
  checkSolverIterations(c.solver_iterations);
}

void checkOptions(const AuditCommand& c) { checkRate(c.rate); }

void checkOptions(const RenderCommand& c) {
  checkOptions(c.replay);
  checkEvery(c.every);
  checkLod(c.lod);
  checkDuration(c.duration);
}

void checkOptions(const ExportCommand& c) {
  checkOptions(c.replay);
  checkFps(c.fps, c.replay.rate);
  checkLod(c.lod);
  checkDuration(c.duration);
  if (c.manifest.empty() == c.logs.empty())
    throw OptionError("manifest", c.manifest.empty() ? "give the logs, or --manifest FILE"
                                                     : "give the logs or --manifest FILE, not both");
  if (!c.shard.empty()) {
    try {
      parseShard(c.shard);
    } catch (const std::invalid_argument& e) {
      throw OptionError("shard", e.what());
    }
  }
}

TeleopLog LogSource::open(LogReadReport* report) const {
  ImportOptions o;
  if (!side.empty()) o.side = twin::parseHandSide(side);
  o.fps = fps;
  o.array = array;
  o.frame = frame;
  o.convention = convention;
  o.columns = columns;
  o.time_units = time_units;
  o.trajectory = trajectory;
  o.topic_map = topic_map;
  TeleopLog opened = openLog(log, from, o, report);
  std::string overlay = calibration_overlay;
  // Else the overlay the log's metadata names (`calibration_overlay`), a
  // file in the log's folder or below it: a log cannot point its reader
  // anywhere else (the server's data root stays the limit).
  const auto named = opened.meta.extra.find("calibration_overlay");
  if (overlay.empty() && named != opened.meta.extra.end() && !named->second.empty()) {
    const fs::path rel(named->second);
    const bool inside = rel.is_relative() && std::none_of(rel.begin(), rel.end(), [](const fs::path& p) { return p == ".."; });
    if (!inside)
      throw LogError(log, 0, "metadata calibration_overlay '" + named->second +
                                 "' must name a file in the log's folder or below it (no absolute path, no '..')");
    overlay = (fs::path(log).parent_path() / rel).string();
    if (!fs::exists(overlay))
      throw LogError(log, 0, "metadata calibration_overlay names " + overlay + ", which is not there");
  }
  if (!overlay.empty()) applyOperatorCalibration(opened, retarget::loadOperatorCalibration(overlay));
  return opened;
}

nlohmann::json runCalibrateCommand(const CalibrateCommand& a, const CommandHooks& hooks) {
  if (a.out.empty()) throw OptionError("out", "give the overlay file to write");
  std::vector<PoseSegment> given;
  for (const auto& text : a.poses) {
    try {
      given.push_back(parsePoseSegment(text));
    } catch (const std::invalid_argument& e) {
      throw OptionError("pose", e.what());
    }
  }
  ReplayCommand r;
  r.log = a.log;
  r.robot = a.robot;
  r.mapping = a.mapping;
  const PreparedReplay p = prepareReplay(r, hooks);
  const std::vector<PoseSegment> segments = calibrationSegments(p.log, given);
  std::ostream& out = textOut(hooks);
  retarget::OperatorCalibration cal;
  cal.hand_map = p.mapping_name;
  nlohmann::json summary = {{"hand_map", p.mapping_name}, {"segments", segments.size()}, {"out", a.out}};
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    const int s = TeleopLog::index(side);
    const char* name = side == HandSide::kLeft ? "left" : "right";
    if (p.log.glove[s].empty()) continue;
    const auto poses = calibrationPosesOf(p.log, side, segments);
    if (poses.size() < 2)
      throw std::runtime_error(a.log.log + ": " + std::to_string(poses.size()) + " calibration pose(s) held for the " +
                               name + " hand; label the holds (" + calibrationPoseNames().front() + ", " +
                               calibrationPoseNames()[1] + ", ...) or give them with --pose NAME=T0:T1");
    const retarget::CalibrationFit fit = retarget::fitGloveBias(*p.maps[s], poses);
    cal.hands[s] = fit.bias;
    std::vector<std::string> used;
    for (const auto& pose : poses) used.push_back(pose.name);
    summary[name] = {{"poses", used},
                     {"rms_target_deg_before", fit.rms_target_rad_before * 180 / M_PI},
                     {"rms_target_deg_after", fit.rms_target_rad * 180 / M_PI},
                     {"rms_reading_after", fit.rms_reading},
                     {"gain", fit.bias.gain},
                     {"offset", fit.bias.offset},
                     {"gain_identified", fit.gain_identified}};
    std::string alike;
    for (int i = 0; i < 20; ++i)
      if (!fit.gain_identified[i]) alike += (alike.empty() ? "" : ", ") + std::to_string(i);
    out << "  " << name << " hand: " << poses.size() << " poses, robot targets off by "
        << fit.rms_target_rad_before * 180 / M_PI << " deg rms before, " << fit.rms_target_rad * 180 / M_PI
        << " deg after" << (alike.empty() ? "" : "; value(s) " + alike + " alike in every pose: offset only, gain 1")
        << "\n";
  }
  if (!cal.hands[0] && !cal.hands[1]) throw std::runtime_error(a.log.log + ": no glove samples to calibrate from");
  twin::writeFileAtomically(a.out, retarget::operatorCalibrationYaml(
                                       cal, "egotwin calibrate: the glove bias of the operator of " +
                                                fs::path(a.log.log).filename().string() +
                                                " (reading = gain * true + offset, per value in enum slot order);\n"
                                                "apply with --calibration-overlay (docs/repair.md)"));
  out << "wrote " << a.out << "\n";
  return summary;
}

nlohmann::json runReplayCommand(const ReplayCommand& a, const CommandHooks& hooks) {
  return runReplayCommand(a, hooks, {});
}

nlohmann::json runReplayCommand(const ReplayCommand& a, const CommandHooks& hooks,
                                const std::function<void(const ReplayFrame&)>& on_frame) {
  checkOptions(a);
  const PreparedReplay p = prepareReplay(a, hooks);
  const auto& model = p.model;
  Replay replay(p.model, p.maps, p.calibration, p.options);
  const Timeline timeline(p.log, a.rate);
  ReplayReport report(replay, timeline, fs::path(a.log.log).filename().string());
  std::optional<ReplayMcap> mcap;
  if (!a.mcap.empty()) mcap.emplace(a.mcap, model);
  replay.run(timeline, [&](const ReplayFrame& f) {
    report.add(f);
    if (mcap) mcap->add(f);
    if (hooks.frame) hooks.frame(model, f, nullptr);
    if (on_frame) on_frame(f);
    step(hooks, "replay", f.index + 1, timeline.frameCount());
  });
  if (!a.out.empty()) report.write(a.out);
  if (mcap) mcap->close();
  const auto summary = report.summary();
  std::ostream& out = textOut(hooks);
  out << "replayed " << summary["frames"] << " frames (" << summary["duration_s"].get<double>() << " s) of "
      << a.log.log << " on " << model->name << " with " << p.mapping_name << "\n";
  for (const char* side : {"left", "right"}) {
    const auto& s = summary["sides"][side];
    out << "  " << side << ": IK success " << s["ik_success"].get<double>() * 100 << "% of " << s["arm_frames"]
        << " arm frames, hand mapped on " << s["hand_frames"] << " frames, clamped on " << s["hand_clamped_frames"]
        << "\n";
  }
  if (summary.contains("robot_tracking")) {
    const auto& real = summary["robot_tracking"];
    std::string worst;
    double worst_rms = -1;
    for (const auto& [name, j] : real["joints"].items())
      if (j["twin_rms"].get<double>() > worst_rms) {
        worst_rms = j["twin_rms"].get<double>();
        worst = name;
      }
    out << "  against the real robot: " << real["joints"].size() << " joints over " << real["frames"]
        << " frames; the twin's worst rms " << (worst.empty() ? 0.0 : worst_rms) << " (" << (worst.empty() ? "-" : worst)
        << "); " << real["joints_not_in_the_model"].size() << " recorded joint(s) not in the model\n";
  }
  if (!a.out.empty()) out << "  wrote " << a.out << "/{trajectory.csv, wrists.csv, actions.csv, summary.json}\n";
  if (mcap) out << "  wrote " << a.mcap << " (docs/foxglove.md)\n";
  return summary;
}

nlohmann::json runAuditCommand(const AuditCommand& a, const CommandHooks& hooks) {
  checkOptions(a);
  namespace rt = egotwin::retarget;
  const std::string assets = findAssetsDir();
  LogReadReport read_report;
  const TeleopLog log = a.log.open(&read_report);
  warn(hooks, read_report);
  RobotRequest request = a.robot;
  if (request.robot.empty()) request.robot = log.meta.robot.empty() ? "r1pro_tesollo" : log.meta.robot;
  const auto model = loadRobot(request);
  std::vector<std::string> mappings;
  for (size_t start = 0; start < a.mappings.size();) {
    const size_t comma = a.mappings.find(',', start);
    const std::string name = a.mappings.substr(start, comma == std::string::npos ? std::string::npos : comma - start);
    if (!name.empty()) mappings.push_back(name);
    if (comma == std::string::npos) break;
    start = comma + 1;
  }
  if (mappings.empty()) {
    const bool gloves = !log.glove[0].empty() || !log.glove[1].empty();
    mappings.push_back(
        defaultHandMap(*model, gloves ? rt::HandMapInput::kManus : rt::HandMapInput::kKeypointAngles, assets + "/maps"));
  }
  const rt::WristCalibration calibration =
      rt::loadWristCalibration(a.calibration.empty() ? assets + "/calibration/quest_r1pro.yaml" : a.calibration);
  AuditOptions options;
  if (a.repair) options.repair = twin::PoseRepairOptions{};
  if (a.hands != Hands::kBoth) options.sides = {a.hands == Hands::kLeft ? HandSide::kLeft : HandSide::kRight};
  const Timeline timeline(log, a.rate);
  // Progress over all mappings' frames together.
  const std::size_t total = timeline.frameCount() * mappings.size();
  std::size_t done = 0;
  options.on_frame = [&] { step(hooks, "audit", ++done, total); };
  std::optional<AuditMcap> mcap;
  if (!a.mcap.empty()) mcap.emplace(a.mcap, model);
  if (mcap || hooks.frame)
    options.on_audited = [&](const AuditedFrame& f) {
      if (mcap) mcap->add(f);
      if (hooks.frame && f.mapping_index == 0) hooks.frame(model, f.frame, &f.contacts);
    };
  const auto report = auditLog(timeline, model, mappings, calibration, assets + "/maps", a.out,
                               fs::path(a.log.log).filename().string(), options);
  std::ostream& out = textOut(hooks);
  out << "audited " << timeline.frameCount() << " frames of " << a.log.log << " on " << model->name << "\n";
  for (const auto& [name, m] : report["mappings"].items()) {
    out << "  " << name << ": " << m["share_in_collision"].get<double>() * 100 << "% of frames in self-collision, "
        << m["pairs"].size() << " pairs ever in contact, " << m["limit_violations"].size()
        << " joints past a limit before clamping\n";
    if (m.contains("repair"))
      out << "    repaired: " << m["repair"]["frames_in_collision_after"].get<std::size_t>()
          << " frames still deeper than 1 mm, " << m["repair"]["frames_failed"].get<std::size_t>()
          << " repairs failed, mean joint change " << m["repair"]["joint_change_rad"]["mean"].get<double>()
          << " rad\n";
  }
  out << "  wrote " << a.out << "/{report.json, frames.csv, audit.png}\n";
  if (mcap) {
    mcap->close();
    out << "  wrote " << a.mcap << " (docs/foxglove.md)\n";
  }
  return report;
}


nlohmann::json runRenderCommand(const RenderCommand& a, const CommandHooks& hooks) {
  checkOptions(a);
#if EGOTWIN_HAVE_EGL
  PreparedReplay p = prepareReplay(a.replay, hooks);
  if (a.duration > 0) keepFirstSeconds(p.log, a.duration);
  const std::string scene_file = resolveScene(a.scene, p.log);
  std::optional<twin::TaskScene> scene;
  if (!scene_file.empty()) scene = twin::loadTaskScene(scene_file);
  std::string why;
  if (!render::eglAvailable(&why)) throw std::runtime_error("rendering needs EGL and OpenGL 3.3: " + why);
  const render::EglContext context;
  RenderJobOptions options;
  options.every = a.every;
  options.video = !a.no_video;
  options.video_codec = a.video_codec;
  options.images = !a.no_images;
  options.frame.skeleton = a.overlay == Overlay::kSkeleton;
  options.frame.human = a.human;
  options.frame.renderer.lod_ratio = a.lod;
  options.frame.cameras = splitCameras(a.cameras);
  // With --mcap: the replay's robot every frame, and each rendered frame's
  // colour image per camera as a foxglove.CompressedImage (JPEG) on
  // /camera/<name>/image.
  std::optional<ReplayMcap> mcap;
  std::map<std::string, std::uint16_t> image_channels;
  if (!a.replay.mcap.empty() || hooks.frame)
    options.on_replayed = [&](const ReplayFrame& f) {
      if (mcap) mcap->add(f);
      if (hooks.frame) hooks.frame(p.model, f, nullptr);
    };
  if (!a.replay.mcap.empty()) {
    mcap.emplace(a.replay.mcap, p.model);
    options.on_rendered = [&](const ReplayFrame& f, const std::vector<const twin::CameraDesc*>& cameras,
                              const RenderedViews& views) {
      for (std::size_t c = 0; c < cameras.size(); ++c) {
        const std::string& name = cameras[c]->name;
        if (!image_channels.count(name))
          image_channels[name] = mcap->channel("/camera/" + name + "/image", "foxglove.CompressedImage",
                                               foxglove::compressedImageSchema());
        mcap->write(image_channels[name], f.t,
                    foxglove::compressedImage(name, render::encodeJpeg(views.robot[c].color),
                                              foxglove::nanoseconds(f.t)));
      }
    };
  }
  Replay replay(p.model, p.maps, p.calibration, p.options);
  const Timeline timeline(p.log, a.replay.rate);
  const auto summary =
      runRenderJob(p.model, replay, timeline, scene ? &*scene : nullptr, context, options, a.replay.out,
                   [&](std::size_t done, std::size_t total) { step(hooks, "render", done, total); });
  std::ostream& out = textOut(hooks);
  out << "rendered " << summary["frames"] << " frames of " << a.replay.log.log << " on " << p.model->name
      << (scene ? " in the " + scene->name + " scene" : std::string()) << " with " << context.renderer() << " ("
      << summary["frames_per_s"].get<double>() << " frames/s)\n";
  out << "  wrote " << a.replay.out << "/: per camera <camera>_NNNNNN.png, _depth_ (mm), _seg_, "
      << "<camera>.mp4, <camera>.yaml" << (a.human ? ", and the human_ views" : "") << ", summary.json\n";
  if (mcap) {
    mcap->close();
    out << "  wrote " << a.replay.mcap << " (docs/foxglove.md)\n";
  }
  return summary;
#else
  (void)a;
  (void)hooks;
  throw std::runtime_error("this egotwin was built without EGL (EGOTWIN_WITH_EGL=OFF): rendering is unavailable");
#endif
}

// Replays each log and writes its episodes into one dataset, resuming a
// dataset an earlier run of the same export left unfinished.
nlohmann::json runExportCommand(const ExportCommand& a, const CommandHooks& hooks) {
  checkOptions(a);
#if EGOTWIN_HAVE_EGL
  std::string why;
  if (!render::eglAvailable(&why)) throw std::runtime_error("exporting needs EGL and OpenGL 3.3: " + why);
  const render::EglContext context;
  DatasetExportOptions options;
  options.format = a.format;
  options.fps = a.fps;
  options.video_codec = a.video_codec;
  options.embodiment = a.embodiment;
  options.frame.skeleton = a.overlay == Overlay::kSkeleton;
  options.frame.renderer.lod_ratio = a.lod;
  options.frame.cameras = splitCameras(a.cameras);
  // The export's logs (with a manifest's tasks) and the run of them this process writes.
  std::vector<ManifestEntry> logs;
  if (!a.manifest.empty()) {
    logs = readManifest(a.manifest);
  } else {
    for (const auto& l : a.logs) logs.push_back({l, "", 0});
  }
  std::size_t first = 0, end = logs.size();
  if (!a.shard.empty()) {
    const ExportShard shard = parseShard(a.shard);
    first = shard.firstLog(logs.size());
    end = shard.endLog(logs.size());
    options.shard = DatasetExportOptions::Shard{shard, first};
  }
  std::ostream& out = textOut(hooks);
  if (options.shard)
    out << "shard " << options.shard->of.index << "/" << options.shard->of.count << ": logs " << first << " to "
        << (end == first ? first : end - 1) << " of " << logs.size() << (end == first ? " (none)" : "") << "\n";
  std::optional<DatasetExport> dataset;
  // A shard without logs still writes its (empty) folder: the robot comes from the export's first log.
  auto open = [&](const std::string& log) {
    ReplayCommand r = a.replay;
    r.log.log = log;
    PreparedReplay p = prepareReplay(r, hooks);
    if (a.duration > 0) keepFirstSeconds(p.log, a.duration);
    if (!dataset) dataset.emplace(a.out, p.model, context, options);
    return p;
  };
  if (first == end) open(logs.at(0).log);
  for (std::size_t i = first; i < end; ++i) {
    const ManifestEntry& entry = logs[i];
    const std::string where = a.manifest.empty() ? entry.log : a.manifest + ":" + std::to_string(entry.line);
    try {
      PreparedReplay p = open(entry.log);
      if (dataset->logDone(i - first)) {
        out << "  " << entry.log << ": whole already, kept\n";
        continue;
      }
      const std::string scene_file = resolveScene(a.scene, p.log);
      std::optional<twin::TaskScene> scene;
      if (!scene_file.empty()) scene = twin::loadTaskScene(scene_file);
      Replay replay(p.model, p.maps, p.calibration, p.options);
      const Timeline timeline(p.log, a.replay.rate);
      const ExportSource source{fs::path(entry.log).filename().string(), &replay, &timeline,
                                scene ? &*scene : nullptr, entry.task};
      const int n = dataset->addLog(i - first, source, [&](std::size_t done, std::size_t total) {
        step(hooks, "export " + source.name, done, total);
      });
      out << "  " << entry.log << ": " << n << " episode(s) of " << dataset->framesOf(source) << " frames\n";
    } catch (const std::exception& e) {
      if (a.manifest.empty()) throw;
      throw std::runtime_error(where + ": " + e.what());
    }
  }
  if (dataset) {
    out << (options.shard ? "  marking the shard's episodes whole\n" : "  joining the episodes into the dataset's files\n");
    dataset->finish();
  }
  const auto summary = dataset->summary();
  out << "exported " << summary["episodes"] << " episodes (" << summary["frames"] << " frames at " << a.fps
      << " fps, " << choiceName(a.format) << ") into " << a.out << "\n";
  return summary;
#else
  (void)a;
  (void)hooks;
  throw std::runtime_error("this egotwin was built without EGL (EGOTWIN_WITH_EGL=OFF): exporting is unavailable");
#endif
}

}  // namespace egotwin::replay
