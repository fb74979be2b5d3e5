// Shared by the dataset export tests: readers we did not write (hyparquet
// under Node.js for Parquet, ffprobe and FFmpeg for videos), and a short
// synthetic log whose replay, run again, gives the reference values.
#pragma once

#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "replay/dataset/dataset_export.h"
#include "replay/log/assets.h"
#include "replay/log/log_io.h"
#include "replay/log/synthetic_operator.h"
#include "retarget/hand_map.h"
#include "tests/support/test_support.h"

namespace egotwin::replay::dataset_test {

namespace fs = std::filesystem;
using nlohmann::json;

inline std::string slurp(const fs::path& p) {
  std::ifstream in(p, std::ios::binary);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

inline std::string hex32(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, 4);
  char s[9];
  std::snprintf(s, sizeof s, "%08x", b);
  return s;
}

inline float fromHex32(const std::string& h) {
  const std::uint32_t b = static_cast<std::uint32_t>(std::stoul(h, nullptr, 16));
  float v;
  std::memcpy(&v, &b, 4);
  return v;
}

// hyparquet's view of a file (tests/support/node/read_parquet.mjs); null and
// a skip reason when node or the readers are missing.
inline json readParquet(const std::string& path, std::string& skip) {
  std::string out;
  if (test::run("node --version", out) != 0) {
    skip = "node not found: install Node.js (scripts/setup.sh does) to read Parquet back with hyparquet";
    return nullptr;
  }
  const std::string dir = EGOTWIN_PARQUET_READER_DIR;
  if (test::run("cd " + test::shellQuote(dir) +
                    " && flock .npm-ci.lock sh -c '[ node_modules/.package-lock.json -nt package-lock.json ] || "
                    "npm ci --prefer-offline --no-audit --no-fund'",
                out) != 0) {
    skip = "hyparquet is not installed in " + dir + " and npm ci failed";
    return nullptr;
  }
  const std::string json_out = path + ".json";
  if (test::run("node " + test::shellQuote(dir + "/read_parquet.mjs") + " " + test::shellQuote(path) + " " + test::shellQuote(json_out), out) != 0) {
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

inline Probe probe(const fs::path& video) {
  Probe p;
  std::string out;
  EXPECT_EQ(test::run("ffprobe -v error -count_frames -select_streams v:0 -show_entries "
                      "stream=width,height,r_frame_rate,nb_read_frames,codec_name,pix_fmt -of json " + test::shellQuote(video.string()), out), 0)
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
                      test::shellQuote(video.string()), out), 0);
  std::stringstream lines(out);
  for (std::string l; std::getline(lines, l);)
    if (!l.empty() && l.find_first_not_of("0123456789.,") == std::string::npos) p.pts.push_back(std::stod(l));
  return p;
}

// The largest byte of frame n of a video, decoded by FFmpeg.
inline int maxByteOfFrame(const fs::path& video, int n) {
  std::string out;
  const std::string raw = video.string() + ".rgb";
  EXPECT_EQ(test::run("ffmpeg -v error -y -i " + test::shellQuote(video.string()) + " -vf 'select=eq(n\\," + std::to_string(n) +
                      ")' -frames:v 1 -f rawvideo -pix_fmt rgb24 " + test::shellQuote(raw), out), 0) << out;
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

inline const json& column(const json& read, const std::string& name) {
  for (const auto& c : read.at("columns"))
    if (c.at("name") == name) return c.at("values");
  ADD_FAILURE() << "no column " << name;
  static const json none = json::array();
  return none;
}

inline void expectFloats(const json& got, const std::vector<float>& want, const std::string& what) {
  ASSERT_EQ(got.size(), want.size()) << what;
  for (std::size_t i = 0; i < want.size(); ++i)
    EXPECT_NEAR(fromHex32(got[i]), want[i], 1e-6) << what << "[" << i << "]";
}

// The replay frames a 10 fps export of the 2 s, 100 Hz fixture takes.
inline const std::vector<std::size_t> kPicksAt10Fps = {0,   10,  20,  30,  40,  50,  60,  70,  80,  90, 100,
                                                110, 120, 130, 140, 150, 160, 170, 180, 190, 200};

// Episode e's Parquet rows, as hyparquet read them, against the reference
// replay: the robot episode (0) holds the achieved state, the human one (1)
// the commanded pose throughout.
inline void expectEpisodeRows(const json& read, int e, const Fixture& fx, const Timeline& timeline,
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

}  // namespace egotwin::replay::dataset_test
