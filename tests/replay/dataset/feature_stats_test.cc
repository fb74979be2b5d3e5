// replay/dataset/feature_stats against LeRobot's own compute_stats (0.3.3
// for v2.1, 0.6.1 for v3.0) on the same deterministic inputs: this test
// writes the inputs and our statistics to JSON and lerobot_stats_reference.py
// recomputes them with LeRobot and compares.
#include "replay/dataset/feature_stats.h"

#include <gtest/gtest.h>

#include <unistd.h>

#include <cmath>
#include <cstdint>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <string>

namespace egotwin::replay {
namespace {

namespace fs = std::filesystem;
using nlohmann::json;

// A deterministic generator (64-bit LCG) so the Python side can rebuild the
// images from their seed alone.
struct Lcg {
  std::uint64_t s;
  std::uint32_t next() {
    s = s * 6364136223846793005ULL + 1442695040888963407ULL;
    return std::uint32_t(s >> 33);
  }
  double uniform() { return next() / 2147483648.0; }
};

// Pixel (x, y, c) of frame k: a gradient plus noise; the script computes the same formula.
std::uint8_t pixel(std::size_t k, int x, int y, int c) {
  std::uint64_t h = (k * 73856093ULL) ^ (std::uint64_t(x) * 19349663ULL) ^ (std::uint64_t(y) * 83492791ULL) ^
                    (std::uint64_t(c) * 2654435761ULL);
  h = (h ^ (h >> 13)) * 0x5bd1e995ULL;
  return std::uint8_t(((x + 2 * y + 40 * c + int(k)) + int((h >> 7) % 64)) % 256);
}

render::Image frame(std::size_t k, int w, int h) {
  render::Image im;
  im.width = w;
  im.height = h;
  im.data.resize(std::size_t(w) * h * 3);
  for (int y = 0; y < h; ++y)
    for (int x = 0; x < w; ++x)
      for (int c = 0; c < 3; ++c) im.data[(std::size_t(y) * w + x) * 3 + c] = pixel(k, x, y, c);
  return im;
}

// One episode's numeric columns: values, dtype, per-frame shape, as JSON for the script.
struct Episode {
  std::map<std::string, FeatureColumn> columns;
  json inputs;
  void add(const std::string& name, StatType t, std::vector<std::size_t> shape, const std::vector<double>& v) {
    FeatureColumn col(t, shape);
    std::size_t width = 1;
    for (auto d : shape) width *= d;
    for (std::size_t i = 0; i < v.size(); i += width) {
      if (t == StatType::kFloat32) {
        std::vector<float> f(v.begin() + i, v.begin() + i + width);
        col.add(f.data());
      } else {
        col.add(v[i]);
      }
    }
    columns.emplace(name, col);
    std::vector<double> stored;
    for (double x : v) stored.push_back(t == StatType::kFloat32 ? double(float(x)) : x);
    const char* dtype = t == StatType::kFloat32 ? "float32" : t == StatType::kFloat64 ? "float64" : "int64";
    inputs[name] = {{"dtype", dtype}, {"shape", shape}, {"values", stored}};
  }
};

Episode makeEpisode(std::size_t n, std::size_t first_index, std::int64_t episode, std::uint64_t seed) {
  Lcg r{seed};
  Episode e;
  std::vector<double> state, tokens, valid, flat, ts, fi, idx, ep;
  for (std::size_t k = 0; k < n; ++k) {
    // Six dimensions of different scales and offsets: radians, metres, a large offset.
    const double base[6] = {0.3, -1.2, 2.5, 0.0, 1000.0, 1e-4};
    const double spread[6] = {0.5, 0.01, 3.0, 1e-3, 2.0, 1e-5};
    for (int d = 0; d < 6; ++d) state.push_back(base[d] + spread[d] * (r.uniform() - 0.5) + 0.001 * k);
    for (int d = 0; d < 64; ++d) tokens.push_back(d < 32 ? std::sin(0.1 * k + d) : 5.0 + r.uniform());
    valid.push_back(r.uniform() < 0.8 ? 1.0 : 0.0);
    flat.push_back(0.25);
    ts.push_back(double(k) / 30.0);
    fi.push_back(double(k));
    idx.push_back(double(first_index + k));
    ep.push_back(double(episode));
  }
  e.add("observation.state", StatType::kFloat32, {6}, state);
  e.add("action.interleaved", StatType::kFloat32, {2, 32}, tokens);
  e.add("observation.wrist_valid", StatType::kFloat32, {1}, valid);
  e.add("observation.constant", StatType::kFloat32, {1}, flat);
  e.add("timestamp", StatType::kFloat64, {}, ts);
  e.add("frame_index", StatType::kInt64, {}, fi);
  e.add("index", StatType::kInt64, {}, idx);
  e.add("episode_index", StatType::kInt64, {}, ep);
  return e;
}

json ours(const Episode& e, LeRobotStatsVersion v, std::vector<std::map<std::string, FeatureStatistics>>* keep) {
  json j;
  std::map<std::string, FeatureStatistics> m;
  for (const auto& [name, col] : e.columns) {
    m[name] = col.compute(v);
    j[name] = m[name].toJson();
  }
  keep->push_back(m);
  return j;
}

TEST(FeatureStats, SampleIndicesAndStrideFollowLeRobotsFormulas) {
  EXPECT_EQ(leRobotImageSampleCount(1), 1u);
  EXPECT_EQ(leRobotImageSampleCount(37), 37u);
  EXPECT_EQ(leRobotImageSampleCount(500), 105u);  // int(500 ** 0.75)
  EXPECT_EQ(leRobotImageSampleCount(1000), 177u);
  EXPECT_EQ(leRobotImageSampleCount(20000), 1681u);
  EXPECT_EQ(leRobotImageSampleIndices(37).back(), 36u);
  EXPECT_EQ(leRobotImageStride(640, 480), 4);
  EXPECT_EQ(leRobotImageStride(299, 200), 1);
  EXPECT_EQ(leRobotImageStride(480, 640), 4);
}

TEST(FeatureStats, MatchLeRobotsComputeStats) {
  const fs::path dir = fs::temp_directory_path() / ("egotwin_stats_" + std::to_string(::getpid()));
  fs::create_directories(dir);
  const std::vector<std::size_t> lengths = {137, 20000, 2, 61};
  json doc;
  std::size_t first = 0;
  std::map<LeRobotStatsVersion, std::vector<std::map<std::string, FeatureStatistics>>> kept;
  for (std::size_t e = 0; e < lengths.size(); ++e) {
    const Episode ep = makeEpisode(lengths[e], first, std::int64_t(e), 17 + e);
    first += lengths[e];
    json rec;
    rec["inputs"] = ep.inputs;
    rec["v21"] = ours(ep, LeRobotStatsVersion::kV21, &kept[LeRobotStatsVersion::kV21]);
    rec["v30"] = ours(ep, LeRobotStatsVersion::kV30, &kept[LeRobotStatsVersion::kV30]);
    doc["episodes"].push_back(rec);
  }
  // Cameras: small frames kept whole, 640x480 ones downsampled; episodes
  // short (every frame sampled) and long (100 of 250).
  struct Cam { int w, h; std::size_t length; };
  for (const Cam& c : {Cam{64, 48, 37}, Cam{640, 480, 250}, Cam{320, 400, 3}}) {
    ImageColumn col(c.length);
    for (std::size_t k = 0; k < c.length; ++k)
      if (col.wants(k)) col.add(k, frame(k, c.w, c.h));
    doc["images"].push_back({{"width", c.w}, {"height", c.h}, {"length", c.length},
                             {"sampled", leRobotImageSampleIndices(c.length)},
                             {"v21", col.compute(LeRobotStatsVersion::kV21).toJson()},
                             {"v30", col.compute(LeRobotStatsVersion::kV30).toJson()}});
  }
  // meta/stats.json: aggregate_stats over every episode, and the fold a recording does.
  for (auto [v, key] : {std::pair{LeRobotStatsVersion::kV21, "v21"}, std::pair{LeRobotStatsVersion::kV30, "v30"}}) {
    for (const auto& [name, unused] : kept[v].front()) {
      std::vector<FeatureStatistics> parts;
      for (const auto& m : kept[v]) parts.push_back(m.at(name));
      doc["aggregate"][key][name] = aggregateStats(parts).toJson();
      doc["fold"][key][name] = foldEpisodeStats(parts).toJson();
    }
  }
  std::ofstream(dir / "ours.json") << doc.dump();

  const char* env = std::getenv("EGOTWIN_LEROBOT_PYTHON");
  const std::string python = env && *env ? env : EGOTWIN_LEROBOT_PYTHON_DEFAULT;
  const char* env21 = std::getenv("EGOTWIN_LEROBOT_V21_PYTHON");
  const std::string v21 = env21 && *env21 ? env21 : EGOTWIN_LEROBOT_V21_PYTHON_DEFAULT;
  if (python.empty() || !fs::exists(python)) {
    fs::remove_all(dir);
    GTEST_SKIP() << "EGOTWIN_LEROBOT_PYTHON (a Python with lerobot 0.6.1) is not set; LeRobot's statistics not compared";
  }
  const std::string cmd = python + " " + EGOTWIN_STATS_SCRIPT + " --ours " + (dir / "ours.json").string() +
                          (v21.empty() ? "" : " --v21-python " + v21) + " --report " + (dir / "report.json").string();
  const int rc = std::system(cmd.c_str());
  std::ifstream report_in(dir / "report.json");
  std::string report((std::istreambuf_iterator<char>(report_in)), {});
  EXPECT_EQ(rc, 0) << cmd << "\n" << report;
  std::cout << report << "\n";
  fs::remove_all(dir);
}

}  // namespace
}  // namespace egotwin::replay
