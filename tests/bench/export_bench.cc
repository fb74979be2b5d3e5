// egotwin-bench export: the dataset export end to end (replay under PD at
// 100 Hz, rendering, video encoding as LeRobot's (AV1 by libsvtav1 where
// FFmpeg has it: replay/dataset/video_writer.h), Parquet and meta), on whatever EGL
// gives (Mesa llvmpipe on a machine without a GPU).
//
// `lerobot` (v3.0; `lerobot_v21` the same as v2.1): r1pro_tesollo on the embedded models, a synthetic
// tomato-sorting log of kSeconds (seed 1) at 30 fps, every camera (ego 1280x720 and
// both 640x480 wrist fisheyes), robot episode only: frames_per_s (dataset
// frames per wall second) and mb_per_minute (bytes on disk per minute of
// episode). `lerobot_both`: the same with the paired human episode (two
// episodes per log; frames_per_s counts both). `aloha`: the HDF5 layout,
// whose images are raw uint8, for its mb_per_minute. `random_frame_decode_ms`:
// LeRobot's own decoder fetching one frame at a random time of a 60 s
// episode's ego video (tests/bench/lerobot_decode.py in the lerobot venv of
// scripts/python-envs.sh; "not measured: <why>" without it).
#include <cstdlib>
#include <filesystem>
#include <iostream>
#include <sstream>

#include "render/egl_context.h"
#include "replay/log/assets.h"
#include "replay/dataset/dataset_export.h"
#include "replay/log/synthetic_operator.h"
#include "retarget/hand_map.h"
#include "tests/bench/bench_support.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace egotwin::bench {
namespace {

using nlohmann::json;
namespace rp = egotwin::replay;

constexpr double kSeconds = 4;
constexpr double kDecodeSeconds = 60;  // the episode LeRobot decodes from
constexpr int kDecodeSamples = 100;

// r1pro_tesollo on the embedded models replaying a synthetic tomato-sorting
// log of `seconds` (seed 1) in its scene.
struct TomatoSorting {
  std::shared_ptr<const twin::RobotModel> model = test::preset("r1pro_tesollo");
  std::string assets = rp::findAssetsDir();
  rp::Timeline timeline;
  twin::TaskScene scene;
  rp::Replay replay;

  explicit TomatoSorting(double seconds)
      : timeline(rp::synthesizeLog(synth(seconds)), 100),
        scene(twin::loadTaskScene(assets + "/scenes/tomato_sorting.yaml")),
        replay(model, maps(model, assets), retarget::loadWristCalibration(assets + "/calibration/quest_r1pro.yaml")) {}

  static rp::SynthOptions synth(double seconds) {
    rp::SynthOptions o;
    o.scenario = rp::SynthScenario::kTomatoSorting;
    o.duration_s = seconds;
    return o;
  }
  static std::array<std::shared_ptr<const retarget::HandMap>, 2> maps(
      const std::shared_ptr<const twin::RobotModel>& model, const std::string& assets) {
    const auto config = retarget::loadHandMap(retarget::resolveHandMap("manus_dg5f_egopi", assets + "/maps"));
    return {std::make_shared<retarget::HandMap>(config, model, twin::HandSide::kLeft),
            std::make_shared<retarget::HandMap>(config, model, twin::HandSide::kRight)};
  }
};

json measure(const render::EglContext& context, rp::DatasetFormat format, rp::EmbodimentChoice embodiment,
             double seconds) {
  TomatoSorting rig(seconds);
  test::TempDir dir;
  rp::DatasetExportOptions options;
  options.format = format;
  options.fps = 30;
  options.embodiment = embodiment;
  rp::DatasetExport dataset((dir.path() / "ds").string(), rig.model, context, options);
  const rp::ExportSource source{"tomato_sorting", &rig.replay, &rig.timeline, &rig.scene, ""};
  const auto start = Clock::now();
  const int episodes = dataset.addLog(0, source);
  dataset.finish();
  const double wall = elapsedUs(start) / 1e6;
  const json summary = dataset.summary();
  const double frames = summary["frames"].get<double>();
  const double minutes = frames / episodes / options.fps / 60;
  return {{"episodes", episodes},
          {"frames", frames},
          {"seconds", wall},
          {"frames_per_s", frames / wall},
          {"bytes", summary["bytes"]},
          {"mb_per_minute", summary["bytes"].get<double>() / 1e6 / minutes / episodes},
          {"cameras", summary["cameras"]},
          {"codec", summary["codec"]}};
}

// A 60 s tomato-sorting episode (as `egotwin synth-log --duration 60` writes
// it), ego camera only, exported as the default format; then LeRobot's
// decoder on it. A string saying why where that cannot run.
json randomFrameDecode(const render::EglContext& context) {
  const char* env = std::getenv("EGOTWIN_LEROBOT_PYTHON");
  const std::string python = env && *env ? env : EGOTWIN_LEROBOT_PYTHON;
  if (!std::filesystem::exists(python))
    return "not measured: no lerobot venv at " + python + " (scripts/python-envs.sh BUILD_DIR builds it)";
  TomatoSorting rig(kDecodeSeconds);
  test::TempDir dir;
  const std::string root = (dir.path() / "ds").string();
  {
    rp::DatasetExportOptions options;
    options.frame.cameras = {"ego"};
    rp::DatasetExport dataset(root, rig.model, context, options);
    dataset.addLog(0, {"tomato_sorting", &rig.replay, &rig.timeline, &rig.scene, ""});
    dataset.finish();
  }
  std::string out;
  const std::string script = std::string(EGOTWIN_BENCH_SOURCE_DIR) + "/lerobot_decode.py";
  const int rc = test::run(test::shellQuote(python) + " " + test::shellQuote(script) + " " + test::shellQuote(root) +
                               " observation.images.ego " + std::to_string(kDecodeSamples),
                           out);
  // The JSON is the last line; LeRobot logs its backend choice before it.
  std::string last, line;
  for (std::istringstream lines(out); std::getline(lines, line);)
    if (!line.empty() && line[0] == '{') last = line;
  if (rc != 0 || last.empty()) return "not measured: lerobot_decode.py failed (" + std::to_string(rc) + "): " + out;
  json result = json::parse(last);
  result["episode_seconds"] = kDecodeSeconds;
  return result;
}

}  // namespace

json benchExport() {
  std::string why;
  if (!render::eglAvailable(&why)) {
    std::cerr << "egotwin-bench export: EGL unavailable: " << why << "\n";
    return {{"error", "EGL unavailable: " + why}};
  }
  render::EglContext context;
  json out;
  out["gl_renderer"] = context.renderer();
  out["log_seconds"] = kSeconds;
  out["fps"] = 30;
  out["lerobot"] = measure(context, rp::DatasetFormat::kLeRobot, rp::EmbodimentChoice::kRobot, kSeconds);
  out["lerobot_v21"] = measure(context, rp::DatasetFormat::kLeRobotV21, rp::EmbodimentChoice::kRobot, kSeconds);
  out["lerobot_both"] = measure(context, rp::DatasetFormat::kLeRobot, rp::EmbodimentChoice::kBoth, kSeconds);
  out["aloha"] = measure(context, rp::DatasetFormat::kAloha, rp::EmbodimentChoice::kRobot, 1.0);
  out["frames_per_s"] = out["lerobot"]["frames_per_s"];
  out["mb_per_minute"] = out["lerobot"]["mb_per_minute"];
  const json decode = randomFrameDecode(context);
  out["random_frame_decode"] = decode;
  out["random_frame_decode_ms"] = decode.is_object() ? decode["random_frame_decode_ms"] : decode;
  return out;
}

}  // namespace egotwin::bench
