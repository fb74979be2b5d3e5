// replay/dataset_export's datasets read back by readers we did not write:
// hyparquet under Node.js for the Parquet files, ffprobe for the videos,
// h5py (Debian's /usr/bin/python3) for the ALOHA episodes. Values are
// compared with a second, independent run of the same replay (a replay is
// deterministic): the wrist poses and the hand joints looked up by the
// feature names. Short logs, small fps and few cameras, so llvmpipe does
// it in seconds; skipped where EGL is unavailable.
#include "replay/dataset/dataset_export.h"

#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>

#include <nlohmann/json.hpp>

#include "render/egl_context.h"
#include "replay/log/assets.h"
#include "replay/log/log_io.h"
#include "replay/log/synthetic_operator.h"
#include "retarget/hand_map.h"
#include "tests/support/temp_dir.h"
#include "tests/support/egl_support.h"
#include "tests/support/test_support.h"
#include "tests/replay/dataset/dataset_test_support.h"

namespace fs = std::filesystem;
using nlohmann::json;

namespace egotwin::replay {
namespace {

using namespace dataset_test;


TEST(DatasetFrames, NearestReplayFrameToEachOutputTime) {
  // 2 s at 100 Hz (201 frames) at 30 fps: k/30 s -> frame round(k * 100 / 30).
  const auto f = datasetFrames(201, 100, 30);
  ASSERT_EQ(f.size(), 61u);  // 0 .. 60/30 = 2 s
  EXPECT_EQ(f[1], 3u);        // 3.33 -> 3
  EXPECT_EQ(f[2], 7u);        // 6.67 -> 7
  EXPECT_EQ(f[60], 200u);
  for (std::size_t k = 0; k < f.size(); ++k) EXPECT_LE(std::abs(f[k] / 100.0 - k / 30.0), 0.005 + 1e-12);
  EXPECT_EQ(datasetFrames(201, 100, 10)[3], 30u);
  EXPECT_THROW(datasetFrames(201, 100, 120), std::invalid_argument);
  EXPECT_THROW(datasetFrames(201, 100, 0), std::invalid_argument);
  EXPECT_TRUE(datasetFrames(0, 100, 30).empty());
}

// meta/info.json, episodes.jsonl and tasks.jsonl of a robot + human export
// of one log (T frames an episode); returns info.json.
json expectLeRobotMeta(const fs::path& out, std::size_t T, const std::string& task_text) {
  const json info = json::parse(slurp(out / "meta/info.json"));
  EXPECT_EQ(info["codebase_version"], "v2.1");
  EXPECT_EQ(info["total_episodes"], 2);
  EXPECT_EQ(info["total_frames"], 2 * T);
  EXPECT_EQ(info["total_videos"], 4);
  EXPECT_EQ(info["fps"], 10);
  EXPECT_EQ(info["splits"]["train"], "0:2");
  EXPECT_EQ(info["features"]["observation.state"]["shape"], json({58}));
  EXPECT_EQ(info["features"]["action"]["shape"], json({58}));
  EXPECT_EQ(info["features"]["observation.arm_q"]["shape"], json({14}));
  EXPECT_EQ(info["features"]["action.interleaved"]["shape"], json({2, 32}));
  EXPECT_EQ(info["features"]["observation.images.ego"]["shape"], json({720, 1280, 3}));
  EXPECT_EQ(info["features"]["observation.images.right_wrist"]["shape"], json({480, 640, 3}));

  std::vector<json> episodes;
  {
    std::ifstream in(out / "meta/episodes.jsonl");
    for (std::string l; std::getline(in, l);) episodes.push_back(json::parse(l));
  }
  EXPECT_EQ(episodes.size(), 2u);
  if (episodes.size() == 2) {
    EXPECT_EQ(episodes[0]["embodiment"], "robot");
    EXPECT_EQ(episodes[1]["embodiment"], "human");
    EXPECT_EQ(episodes[0]["paired_episode_index"], 1);
    EXPECT_EQ(episodes[1]["paired_episode_index"], 0);
    EXPECT_EQ(episodes[0]["length"], T);
    EXPECT_EQ(episodes[0]["tasks"][0], task_text);
  }
  const json task = json::parse(slurp(out / "meta/tasks.jsonl"));
  EXPECT_EQ(task["task"], task_text);
  return info;
}

// Episode e's two videos, as ffprobe and FFmpeg read them: frames, rate,
// size, frame times, and a picture (black for the human's wrist camera).
void expectEpisodeVideos(const fs::path& out, int e, std::size_t T) {
  const bool human = e == 1;
  for (const std::string cam : {"ego", "right_wrist"}) {
    const fs::path video = out / "videos/chunk-000" / ("observation.images." + cam) /
                           ("episode_00000" + std::to_string(e) + ".mp4");
    const Probe p = probe(video);
    // The codec info.json names (LeRobot's encoding: replay/dataset/video_writer.h).
    const json info = json::parse(slurp(out / "meta/info.json"));
    EXPECT_EQ(p.codec, info["features"]["observation.images." + cam]["info"]["video.codec"]) << video;
    EXPECT_TRUE(p.codec == "av1" || p.codec == "h264") << p.codec;
    EXPECT_EQ(p.pix_fmt, "yuv420p") << video;
    EXPECT_EQ(p.frames, int(T)) << video;
    EXPECT_EQ(p.rate, "10/1") << video;
    EXPECT_EQ(p.width, cam == "ego" ? 1280 : 640);
    EXPECT_EQ(p.height, cam == "ego" ? 720 : 480);
    ASSERT_EQ(p.pts.size(), T) << video;
    for (std::size_t k = 0; k < T; ++k) EXPECT_NEAR(p.pts[k], k / 10.0, 1e-4);
    const int brightest = maxByteOfFrame(video, 5);
    if (human && cam == "right_wrist")
      EXPECT_LE(brightest, 2) << "a human episode's wrist frames are black";
    else
      EXPECT_GT(brightest, 50) << video << " holds a picture";
  }
}

// episodes_stats: the action's mean over the robot episode, from the reference.
void expectRobotEpisodeStats(const fs::path& out, const Fixture& fx, const std::vector<ReplayFrame>& reference,
                             const json& names) {
  const std::vector<std::size_t>& picks = kPicksAt10Fps;
  const std::size_t T = picks.size();
  std::ifstream stats_in(out / "meta/episodes_stats.jsonl");
  std::string line;
  std::getline(stats_in, line);
  const json stats = json::parse(line)["stats"];
  EXPECT_EQ(stats["action"]["count"], json({T}));
  for (int i : {0, 5, 20, 40}) {
    double mean = 0;
    for (std::size_t k = 0; k < T; ++k) mean += fx.expected(reference[picks[k]], names, false)[i] / double(T);
    EXPECT_NEAR(stats["action"]["mean"][i].get<double>(), mean, 1e-5) << "action " << i;
  }
  EXPECT_EQ(stats["observation.images.ego"]["mean"].size(), 3u);
  EXPECT_EQ(stats["action.interleaved"]["mean"].size(), 2u);
  EXPECT_EQ(stats["action.interleaved"]["mean"][1].size(), 32u);
  EXPECT_EQ(stats["index"]["max"][0].get<double>(), double(T - 1));
}

TEST(DatasetExport, LeRobotRobotAndHumanEpisodesReadBack) {
  EGOTWIN_REQUIRE_EGL();
  const Fixture fx(2.0);
  const Timeline timeline(fx.log, 100);
  const std::vector<ReplayFrame> reference = fx.frames(timeline);
  test::TempDir dir;
  const fs::path out = dir.path() / "ds";
  const render::EglContext context;
  DatasetExportOptions options;
  options.format = DatasetFormat::kLeRobotV21;
  options.fps = 10;
  options.embodiment = EmbodimentChoice::kBoth;
  options.frame.cameras = {"ego", "right_wrist"};
  {
    DatasetExport ds(out.string(), fx.model, context, options);
    auto replay = fx.replay();
    const ExportSource source{"short.jsonl", replay.get(), &timeline, nullptr, ""};
    EXPECT_EQ(ds.addLog(0, source), 2);
    EXPECT_TRUE(ds.logDone(0));
    EXPECT_EQ(ds.addLog(0, source), 0);  // whole already
  }
  const std::size_t T = kPicksAt10Fps.size();
  const json info = expectLeRobotMeta(out, T, fx.log.task);
  for (int e = 0; e < 2; ++e) {
    std::string skip;
    const fs::path parquet = out / "data/chunk-000" / ("episode_00000" + std::to_string(e) + ".parquet");
    const json read = readParquet(parquet.string(), skip);
    if (!skip.empty()) GTEST_SKIP() << skip;
    ASSERT_FALSE(read.is_null());
    ASSERT_NO_FATAL_FAILURE(expectEpisodeRows(read, e, fx, timeline, reference, info));
    ASSERT_NO_FATAL_FAILURE(expectEpisodeVideos(out, e, T));
  }
  expectRobotEpisodeStats(out, fx, reference, info["features"]["observation.state"]["names"]);
}

TEST(DatasetExport, AlohaEpisodesReadBackWithH5py) {
  EGOTWIN_REQUIRE_EGL();
  std::string out_text;
  if (test::run("/usr/bin/python3 -c 'import h5py'", out_text) != 0)
    GTEST_SKIP() << "h5py not found: install python3-h5py (for /usr/bin/python3)";
  const Fixture fx(1.0);
  const Timeline timeline(fx.log, 100);
  const std::vector<ReplayFrame> reference = fx.frames(timeline);
  test::TempDir dir;
  const fs::path out = dir.path() / "aloha";
  const render::EglContext context;
  DatasetExportOptions options;
  options.format = DatasetFormat::kAloha;
  options.fps = 20;
  options.embodiment = EmbodimentChoice::kBoth;
  options.frame.cameras = {"right_wrist"};
  std::vector<std::string> names;
  {
    DatasetExport ds(out.string(), fx.model, context, options);
    auto replay = fx.replay();
    EXPECT_EQ(ds.addLog(0, ExportSource{"short.jsonl", replay.get(), &timeline, nullptr, ""}), 2);
  }
  const std::string script = dir.write("read.py", R"(import h5py, json, sys
out = {}
for name in sys.argv[1:-1]:
    with h5py.File(name, 'r') as f:
        img = f['/observations/images/right_wrist']
        out[name] = {
            'action': f['/action'][:].tolist(), 'qpos': f['/observations/qpos'][:].tolist(),
            'arm_q': f['/observations/arm_q'][:].tolist(), 'wrist_valid': f['/observations/wrist_valid'][:].tolist(),
            'image_shape': list(img.shape), 'image_dtype': str(img.dtype), 'image_max': [int(img[i].max()) for i in range(img.shape[0])],
            'subtask': [s.decode() if isinstance(s, bytes) else s for s in f['/subtask'][:]],
            'sim': bool(f.attrs['sim']), 'sim_type': type(f.attrs['sim']).__name__,
            'embodiment': f.attrs['embodiment'], 'paired': int(f.attrs['paired_episode_index']), 'fps': float(f.attrs['fps'])}
json.dump(out, open(sys.argv[-1], 'w'))
)");
  const std::string e0 = (out / "episode_0.hdf5").string(), e1 = (out / "episode_1.hdf5").string();
  ASSERT_EQ(test::run("/usr/bin/python3 " + test::shellQuote(script) + " " + test::shellQuote(e0) + " " + test::shellQuote(e1) + " " +
                          test::shellQuote((dir.path() / "read.json").string()), out_text), 0) << out_text;
  const json read = json::parse(slurp(dir.path() / "read.json"));
  // Names as the LeRobot export gives them: left/right {x y z r6d_0..5 joints}.
  json state_names = json::array();
  for (const char* side : {"left", "right"}) {
    for (const char* k : {"x", "y", "z", "r6d_0", "r6d_1", "r6d_2", "r6d_3", "r6d_4", "r6d_5"})
      state_names.push_back(std::string(side) + "." + k);
    for (int f = 1; f <= 5; ++f)
      for (int j = 1; j <= 4; ++j)
        state_names.push_back(std::string(side) + "." + side[0] + "j_dg_" + std::to_string(f) + "_" + std::to_string(j));
  }
  const auto picks = datasetFrames(timeline.frameCount(), 100, 20);
  const std::size_t T = picks.size();
  ASSERT_EQ(T, 21u);
  for (int e = 0; e < 2; ++e) {
    const json& ep = read[e == 0 ? e0 : e1];
    EXPECT_TRUE(ep["sim"].get<bool>());
    EXPECT_EQ(ep["sim_type"], "bool_");
    EXPECT_EQ(ep["embodiment"], e == 0 ? "robot" : "human");
    EXPECT_EQ(ep["paired"], 1 - e);
    EXPECT_EQ(ep["fps"], 20.0);
    EXPECT_EQ(ep["image_shape"], json({T, 480, 640, 3}));
    EXPECT_EQ(ep["image_dtype"], "uint8");
    ASSERT_EQ(ep["action"].size(), T);
    ASSERT_EQ(ep["qpos"][0].size(), 58u);
    ASSERT_EQ(ep["arm_q"][0].size(), 14u);
    for (std::size_t k = 0; k < T; ++k) {
      const ReplayFrame& f = reference[picks[k]];
      const auto action = fx.expected(f, state_names, false);
      const auto state = e == 1 ? action : fx.expected(f, state_names, true);
      for (int i = 0; i < 58; ++i) {
        EXPECT_NEAR(ep["action"][k][i].get<double>(), action[i], 1e-6) << "episode " << e << " frame " << k << " " << i;
        EXPECT_NEAR(ep["qpos"][k][i].get<double>(), state[i], 1e-6) << "episode " << e << " frame " << k << " " << i;
      }
      EXPECT_EQ(ep["wrist_valid"][k], e == 0 ? 1 : 0);
      if (e == 1) {
        EXPECT_EQ(ep["image_max"][k], 0) << "human wrist frames are black";
      }
      const int sub = timeline.subtaskAt(timeline.frameTime(picks[k]));
      EXPECT_EQ(ep["subtask"][k], sub < 0 ? "" : timeline.log().subtasks[sub].text);
    }
    if (e == 0) {
      EXPECT_GT(ep["image_max"][10].get<int>(), 50);
    }
  }
}

TEST(DatasetExport, KilledV21ExportResumesToTheSameDataset) {
  EGOTWIN_REQUIRE_EGL();
  std::string out;
  test::TempDir dir;
  std::vector<std::string> logs;
  for (unsigned seed : {1u, 2u}) {
    SynthOptions o;
    o.scenario = SynthScenario::kTomatoSorting;
    o.duration_s = 1.0;
    o.seed = seed;
    logs.push_back((dir.path() / ("log" + std::to_string(seed) + ".jsonl")).string());
    writeLog(synthesizeLog(o), logs.back());
  }
  const std::string whole = (dir.path() / "whole").string(), resumed = (dir.path() / "resumed").string();
  auto command = [&](const std::string& target) {
    return test::shellQuote(test::egotwinBinary()) + " export " + test::shellQuote(logs[0]) + " " + test::shellQuote(logs[1]) +
           " --robot r1pro_tesollo --format lerobot-v2.1 --fps 10 --cameras ego --embodiment both --out " + test::shellQuote(target);
  };
  ASSERT_EQ(test::run(command(whole), out), 0) << out;
  // SIGKILL once the first episode is whole and before the last is.
  const std::string kill_script = "(" + command(resumed) + " >/dev/null 2>&1 & pid=$!; "
                                  "while kill -0 $pid 2>/dev/null; do "
                                  "grep -qE '\"total_episodes\": [12],' " + test::shellQuote(resumed + "/meta/info.json") +
                                  " 2>/dev/null && { kill -9 $pid; break; }; sleep 0.02; done; wait $pid; "
                                  "grep -o '\"total_episodes\": [0-9]*' " + test::shellQuote(resumed + "/meta/info.json") + ")";
  test::run(kill_script, out);
  ASSERT_NE(out.find("\"total_episodes\": "), std::string::npos) << out;
  const int killed_at = std::stoi(out.substr(out.find(": ") + 2));
  EXPECT_GE(killed_at, 1);
  EXPECT_LT(killed_at, 4) << "the export finished before the kill";
  // Every episode meta/ lists has its files.
  for (int e = 0; e < killed_at; ++e)
    EXPECT_TRUE(fs::exists(fs::path(resumed) / "data/chunk-000" / ("episode_00000" + std::to_string(e) + ".parquet")));
  ASSERT_EQ(test::run(command(resumed), out), 0) << out;
  // The rerun writes only the episodes the killed run had not finished.
  int rewritten = 0;
  for (std::size_t at = out.find(" episode(s)"); at != std::string::npos; at = out.find(" episode(s)", at + 1))
    rewritten += std::stoi(out.substr(out.rfind(": ", at) + 2));
  EXPECT_EQ(rewritten, 4 - killed_at) << out;
  if (killed_at >= 2) {
    EXPECT_NE(out.find("whole already"), std::string::npos) << out;
  }

  auto filesUnder = [](const std::string& root) {
    std::vector<std::string> files;
    for (const auto& e : fs::recursive_directory_iterator(root))
      if (e.is_regular_file()) files.push_back(fs::relative(e.path(), root).string());
    return files;
  };
  std::vector<std::string> a_files = filesUnder(whole), b_files = filesUnder(resumed);
  std::sort(a_files.begin(), a_files.end());
  std::sort(b_files.begin(), b_files.end());
  EXPECT_EQ(a_files, b_files) << "no temporary files left, no episode missing";
  // Videos too: the encoding is bit-exact (replay/dataset/video_writer.h).
  for (const auto& f : a_files) EXPECT_TRUE(slurp(fs::path(whole) / f) == slurp(fs::path(resumed) / f)) << f << " differs";
}

TEST(DatasetExport, RefusesAFolderHoldingAnotherExport) {
  EGOTWIN_REQUIRE_EGL();
  const Fixture fx(0.5);
  test::TempDir dir;
  const render::EglContext context;
  DatasetExportOptions options;
  options.fps = 10;
  options.frame.cameras = {"right_wrist"};
  { DatasetExport ds((dir.path() / "a").string(), fx.model, context, options); }
  options.fps = 20;
  EXPECT_THROW(DatasetExport((dir.path() / "a").string(), fx.model, context, options), std::runtime_error);
  dir.write("b/notes.txt", "mine");
  EXPECT_THROW(DatasetExport((dir.path() / "b").string(), fx.model, context, options), std::runtime_error);
  options.frame.cameras = {"nose"};
  EXPECT_THROW(DatasetExport((dir.path() / "c").string(), fx.model, context, options), std::invalid_argument);
}

}  // namespace
}  // namespace egotwin::replay
