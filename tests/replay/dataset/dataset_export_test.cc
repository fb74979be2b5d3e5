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

namespace fs = std::filesystem;
using nlohmann::json;

namespace egotwin::replay {
namespace {

std::string quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string hex32(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, 4);
  char s[9];
  std::snprintf(s, sizeof s, "%08x", b);
  return s;
}

float fromHex32(const std::string& h) {
  const std::uint32_t b = static_cast<std::uint32_t>(std::stoul(h, nullptr, 16));
  float v;
  std::memcpy(&v, &b, 4);
  return v;
}

// hyparquet's view of a file (tests/support/node/read_parquet.mjs); null and
// a skip reason when node or the readers are missing.
json readParquet(const std::string& path, std::string& skip) {
  std::string out;
  if (test::run("node --version", out) != 0) {
    skip = "node not found: install Node.js (scripts/setup.sh does) to read Parquet back with hyparquet";
    return nullptr;
  }
  const std::string dir = EGOTWIN_PARQUET_READER_DIR;
  if (test::run("cd " + quote(dir) +
                    " && flock .npm-ci.lock sh -c '[ node_modules/.package-lock.json -nt package-lock.json ] || "
                    "npm ci --prefer-offline --no-audit --no-fund'",
                out) != 0) {
    skip = "hyparquet is not installed in " + dir + " and npm ci failed";
    return nullptr;
  }
  const std::string json_out = path + ".json";
  if (test::run("node " + quote(dir + "/read_parquet.mjs") + " " + quote(path) + " " + quote(json_out), out) != 0) {
    ADD_FAILURE() << "hyparquet could not read " << path << ":\n" << out;
    return nullptr;
  }
  json j = json::parse(slurp(json_out));
  fs::remove(json_out);
  return j;
}

// ffprobe's frame count, frame rate, size and frame times of a video.
struct Probe {
  int frames = 0, width = 0, height = 0;
  std::string rate, codec, pix_fmt;
  std::vector<double> pts;
};

Probe probe(const fs::path& video) {
  Probe p;
  std::string out;
  EXPECT_EQ(test::run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                      "stream=width,height,r_frame_rate,nb_read_frames,codec_name,pix_fmt -of json " + quote(video.string()), out), 0)
      << out;
  const json j = json::parse(out.substr(out.find('{')));
  const json& s = j.at("streams").at(0);
  p.width = s.at("width");
  p.height = s.at("height");
  p.rate = s.at("r_frame_rate");
  p.codec = s.at("codec_name");
  p.pix_fmt = s.at("pix_fmt");
  p.frames = std::stoi(s.at("nb_read_frames").get<std::string>());
  EXPECT_EQ(test::run("ffprobe -v error -select_streams v:0 -show_entries frame=pts_time -of csv=p=0 " +
                      quote(video.string()), out), 0);
  std::stringstream lines(out);
  for (std::string l; std::getline(lines, l);)
    if (!l.empty() && l.find_first_not_of("0123456789.,") == std::string::npos) p.pts.push_back(std::stod(l));
  return p;
}

// The largest byte of frame n of a video, decoded by FFmpeg.
int maxByteOfFrame(const fs::path& video, int n) {
  std::string out;
  const std::string raw = video.string() + ".rgb";
  EXPECT_EQ(test::run("ffmpeg -v error -y -i " + quote(video.string()) + " -vf 'select=eq(n\\," + std::to_string(n) +
                      ")' -frames:v 1 -f rawvideo -pix_fmt rgb24 " + quote(raw), out), 0) << out;
  const std::string bytes = slurp(raw);
  fs::remove(raw);
  int m = 0;
  for (unsigned char c : bytes) m = std::max(m, int(c));
  return bytes.empty() ? -1 : m;
}

// A short synthetic log and its replay, run again for the reference values.
struct Fixture {
  TeleopLog log;
  std::shared_ptr<const twin::RobotModel> model = test::preset("r1pro_tesollo");
  std::array<std::shared_ptr<const retarget::HandMap>, 2> maps;
  retarget::WristCalibration calibration;
  ReplayOptions options;

  explicit Fixture(double seconds) {
    SynthOptions o;
    o.scenario = SynthScenario::kTomatoSorting;
    o.duration_s = seconds;
    log = synthesizeLog(o);
    const std::string assets = findAssetsDir();
    const auto config = retarget::loadHandMap(retarget::resolveHandMap("manus_dg5f_egopi", assets + "/maps"));
    maps = {std::make_shared<retarget::HandMap>(config, model, twin::HandSide::kLeft),
            std::make_shared<retarget::HandMap>(config, model, twin::HandSide::kRight)};
    calibration = retarget::loadWristCalibration(assets + "/calibration/quest_r1pro.yaml");
  }
  std::unique_ptr<Replay> replay() const { return std::make_unique<Replay>(model, maps, calibration, options); }

  // The replay's frames (copied: the engine's are gone after on_frame).
  std::vector<ReplayFrame> frames(const Timeline& timeline) const {
    std::vector<ReplayFrame> out;
    replay()->run(timeline, [&](const ReplayFrame& f) {
      out.push_back(f);
      for (auto& s : out.back().side) s.hand = nullptr;
    });
    return out;
  }

  // The per-hand {p, r6d, q} by feature name: p and the rotation's first two
  // columns from the pose, each joint by its name in the model.
  std::vector<float> expected(const ReplayFrame& f, const json& names, bool achieved) const {
    std::vector<float> v;
    for (const auto& n : names) {
      const std::string name = n;
      const int s = name.rfind("left.", 0) == 0 ? 0 : 1;
      const std::string what = name.substr(s == 0 ? 5 : 6);
      const Eigen::Isometry3d& X = achieved ? f.side[s].X_HeadWrist_achieved : f.side[s].X_HeadWrist_target;
      const Eigen::Matrix3d R = X.linear();
      if (what == "x" || what == "y" || what == "z") {
        v.push_back(float(X.translation()[what[0] - 'x']));
      } else if (what.rfind("r6d_", 0) == 0) {
        const int i = what[4] - '0';
        v.push_back(float(R(i % 3, i / 3)));
      } else {
        v.push_back(float((achieved ? f.q_achieved : f.q_target)[model->qIndex(what)]));
      }
    }
    return v;
  }
};

const json& column(const json& read, const std::string& name) {
  for (const auto& c : read.at("columns"))
    if (c.at("name") == name) return c.at("values");
  ADD_FAILURE() << "no column " << name;
  static const json none = json::array();
  return none;
}

void expectFloats(const json& got, const std::vector<float>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < want.size(); ++i)
    EXPECT_NEAR(fromHex32(got[i]), want[i], 1e-6) << what << "[" << i << "]";
}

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

// The replay frames a 10 fps export of the 2 s, 100 Hz fixture takes.
const std::vector<std::size_t> kPicksAt10Fps = {0,   10,  20,  30,  40,  50,  60,  70,  80,  90, 100,
                                                110, 120, 130, 140, 150, 160, 170, 180, 190, 200};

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

// Episode e's Parquet rows, as hyparquet read them, against the reference
// replay: the robot episode (0) holds the achieved state, the human one (1)
// the commanded pose throughout.
void expectEpisodeRows(const json& read, int e, const Fixture& fx, const Timeline& timeline,
                       const std::vector<ReplayFrame>& reference, const json& info) {
  const bool human = e == 1;
  const std::vector<std::size_t>& picks = kPicksAt10Fps;
  const std::size_t T = picks.size();
  const json names = info["features"]["observation.state"]["names"];
  EXPECT_EQ(read["num_rows"], std::to_string(T));
  std::vector<std::string> cols;
  for (const auto& c : read["columns"]) cols.push_back(c["name"]);
  EXPECT_EQ(cols, (std::vector<std::string>{"observation.state", "observation.arm_q", "action", "action.interleaved",
                                            "observation.wrist_valid", "subtask", "timestamp", "frame_index",
                                            "episode_index", "index", "task_index"}));
  for (std::size_t k = 0; k < T; ++k) {
    const ReplayFrame& f = reference[picks[k]];
    const std::string at = " episode " + std::to_string(e) + " frame " + std::to_string(k);
    const auto action = fx.expected(f, names, false);
    expectFloats(column(read, "observation.state")[k], human ? action : fx.expected(f, names, true), "state" + at);
    expectFloats(column(read, "action")[k], action, "action" + at);
    // Tokens: left action then zeros to 32, right action then zeros.
    std::vector<float> tokens(64, 0.0f);
    std::copy(action.begin(), action.begin() + 29, tokens.begin());
    std::copy(action.begin() + 29, action.end(), tokens.begin() + 32);
    // Read back as nested lists: [2][32].
    const json& pair = column(read, "action.interleaved")[k];
    ASSERT_EQ(pair.size(), 2u) << at;
    expectFloats(pair[0], std::vector<float>(tokens.begin(), tokens.begin() + 32), "left token" + at);
    expectFloats(pair[1], std::vector<float>(tokens.begin() + 32, tokens.end()), "right token" + at);
    std::vector<float> arm;
    for (const auto& n : info["features"]["observation.arm_q"]["names"])
      arm.push_back(float((human ? f.q_target : f.q_achieved)[fx.model->qIndex(n)]));
    expectFloats(column(read, "observation.arm_q")[k], arm, "arm_q" + at);
    EXPECT_EQ(column(read, "observation.wrist_valid")[k], hex32(human ? 0.0f : 1.0f)) << at;
    EXPECT_EQ(column(read, "timestamp")[k], hex32(float(k / 10.0))) << at;
    EXPECT_EQ(column(read, "frame_index")[k], std::to_string(k));
    EXPECT_EQ(column(read, "episode_index")[k], std::to_string(e));
    EXPECT_EQ(column(read, "index")[k], std::to_string(e * T + k));
    EXPECT_EQ(column(read, "task_index")[k], "0");
    const int sub = timeline.subtaskAt(timeline.frameTime(picks[k]));
    EXPECT_EQ(column(read, "subtask")[k], sub < 0 ? "" : timeline.log().subtasks[sub].text) << at;
  }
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
  options.fps = 10;
  options.embodiment = EmbodimentChoice::kBoth;
  options.frame.cameras = {"ego", "right_wrist"};
  {
    DatasetExport ds(out.string(), fx.model, context, options);
    auto replay = fx.replay();
    const ExportSource source{"short.jsonl", replay.get(), &timeline, nullptr};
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
    EXPECT_EQ(ds.addLog(0, ExportSource{"short.jsonl", replay.get(), &timeline, nullptr}), 2);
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
  ASSERT_EQ(test::run("/usr/bin/python3 " + quote(script) + " " + quote(e0) + " " + quote(e1) + " " +
                          quote((dir.path() / "read.json").string()), out_text), 0) << out_text;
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

TEST(DatasetExport, KilledExportResumesToTheSameDataset) {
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
    return quote(test::egotwinBinary()) + " export " + quote(logs[0]) + " " + quote(logs[1]) +
           " --robot r1pro_tesollo --fps 10 --cameras ego --embodiment both --out " + quote(target);
  };
  ASSERT_EQ(test::run(command(whole), out), 0) << out;
  // SIGKILL once the first episode is whole and before the last is.
  const std::string kill_script = "(" + command(resumed) + " >/dev/null 2>&1 & pid=$!; "
                                  "while kill -0 $pid 2>/dev/null; do "
                                  "grep -qE '\"total_episodes\": [12],' " + quote(resumed + "/meta/info.json") +
                                  " 2>/dev/null && { kill -9 $pid; break; }; sleep 0.02; done; wait $pid; "
                                  "grep -o '\"total_episodes\": [0-9]*' " + quote(resumed + "/meta/info.json") + ")";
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
