// LeRobot v3.0 exports and `egotwin merge`, read back by readers we did not
// write (hyparquet for the Parquet files, ffprobe and FFmpeg for the
// videos) against a second run of the same replay. LeRobot itself loads
// them in the Python checks (tests/python/). Skipped where EGL is
// unavailable.
#include <gtest/gtest.h>

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/egl_context.h"
#include "replay/dataset/dataset_export.h"
#include "replay/dataset/dataset_merge.h"
#include "tests/replay/dataset/dataset_test_support.h"
#include "tests/support/egl_support.h"
#include "tests/support/temp_dir.h"
#include "tests/support/test_support.h"

namespace egotwin::replay {
namespace {

using namespace dataset_test;

// A double as the hyparquet reader prints it: its 64 bits in hex.
double fromHex64(const json& h) {
  const std::uint64_t b = std::stoull(h.get<std::string>(), nullptr, 16);
  double v;
  std::memcpy(&v, &b, 8);
  return v;
}

// Rows [from, to) of a file hyparquet read, as a file of their own.
json sliceRows(const json& read, std::size_t from, std::size_t to) {
  json out = read;
  out["num_rows"] = std::to_string(to - from);
  for (auto& c : out["columns"]) {
    json values = json::array();
    for (std::size_t r = from; r < to; ++r) values.push_back(c["values"][r]);
    c["values"] = values;
  }
  return out;
}

std::vector<std::string> filesUnder(const fs::path& root) {
  std::vector<std::string> files;
  for (const auto& e : fs::recursive_directory_iterator(root))
    if (e.is_regular_file()) files.push_back(fs::relative(e.path(), root).string());
  std::sort(files.begin(), files.end());
  return files;
}

// A robot + human export of the 2 s fixture at 10 fps, two cameras.
void exportBoth(const Fixture& fx, const Timeline& timeline, const fs::path& out) {
  const render::EglContext context;
  DatasetExportOptions options;
  options.fps = 10;
  options.embodiment = EmbodimentChoice::kBoth;
  options.frame.cameras = {"ego", "right_wrist"};
  DatasetExport ds(out.string(), fx.model, context, options);
  auto replay = fx.replay();
  const ExportSource source{"short.jsonl", replay.get(), &timeline, nullptr, ""};
  EXPECT_EQ(ds.addLog(0, source), 2);
  ds.finish();
}

TEST(LeRobotV30Export, EpisodesShareFilesAndReadBack) {
  EGOTWIN_REQUIRE_EGL();
  const Fixture fx(2.0);
  const Timeline timeline(fx.log, 100);
  const std::vector<ReplayFrame> reference = fx.frames(timeline);
  test::TempDir dir;
  const fs::path out = dir.path() / "ds";
  exportBoth(fx, timeline, out);
  const std::size_t T = kPicksAt10Fps.size();

  const json info = json::parse(slurp(out / "meta/info.json"));
  EXPECT_EQ(info["codebase_version"], "v3.0");
  EXPECT_EQ(info["total_episodes"], 2);
  EXPECT_EQ(info["total_frames"], 2 * T);
  EXPECT_EQ(info["total_tasks"], 1);
  EXPECT_EQ(info["fps"], 10);
  EXPECT_EQ(info["chunks_size"], 1000);
  EXPECT_EQ(info["data_files_size_in_mb"], 100);
  EXPECT_EQ(info["video_files_size_in_mb"], 200);
  EXPECT_EQ(info["data_path"], "data/chunk-{chunk_index:03d}/file-{file_index:03d}.parquet");
  EXPECT_EQ(info["video_path"], "videos/{video_key}/chunk-{chunk_index:03d}/file-{file_index:03d}.mp4");
  EXPECT_FALSE(info.contains("total_videos"));
  EXPECT_FALSE(info.contains("total_chunks"));
  EXPECT_FALSE(fs::exists(out / ".staging")) << "the staging is removed once the dataset is whole";

  // Both episodes' rows in one data file, in order.
  std::string skip;
  const json data = readParquet((out / "data/chunk-000/file-000.parquet").string(), skip);
  if (!skip.empty()) GTEST_SKIP() << skip;
  ASSERT_EQ(data["num_rows"], std::to_string(2 * T));
  for (int e = 0; e < 2; ++e)
    ASSERT_NO_FATAL_FAILURE(expectEpisodeRows(sliceRows(data, e * T, (e + 1) * T), e, fx, timeline, reference, info));

  // Both episodes' frames in one video per camera, the human's wrist frames black.
  for (const std::string cam : {"ego", "right_wrist"}) {
    const fs::path video = out / ("videos/observation.images." + cam) / "chunk-000/file-000.mp4";
    const Probe p = probe(video);
    EXPECT_EQ(p.frames, int(2 * T)) << video;
    EXPECT_EQ(p.rate, "10/1");
    ASSERT_EQ(p.pts.size(), 2 * T);
    for (std::size_t k = 0; k < 2 * T; ++k) EXPECT_NEAR(p.pts[k], k / 10.0, 1e-4) << video << " frame " << k;
    EXPECT_GT(maxByteOfFrame(video, 5), 50) << video;
    if (cam == "right_wrist") {
      EXPECT_LE(maxByteOfFrame(video, int(T) + 5), 2) << "human wrist frames are black";
    }
  }

  // The episodes table points each episode at its rows and its span of each video.
  const json episodes = readParquet((out / "meta/episodes/chunk-000/file-000.parquet").string(), skip);
  ASSERT_EQ(episodes["num_rows"], "2");
  EXPECT_EQ(column(episodes, "episode_index"), json({"0", "1"}));
  EXPECT_EQ(column(episodes, "length"), json({std::to_string(T), std::to_string(T)}));
  EXPECT_EQ(column(episodes, "dataset_from_index"), json({"0", std::to_string(T)}));
  EXPECT_EQ(column(episodes, "dataset_to_index"), json({std::to_string(T), std::to_string(2 * T)}));
  EXPECT_EQ(column(episodes, "data/file_index"), json({"0", "0"}));
  EXPECT_EQ(column(episodes, "tasks")[1], json({fx.log.task}));
  EXPECT_EQ(column(episodes, "embodiment"), json({"robot", "human"}));
  const json& from = column(episodes, "videos/observation.images.ego/from_timestamp");
  const json& to = column(episodes, "videos/observation.images.ego/to_timestamp");
  ASSERT_EQ(from.size(), 2u);
  EXPECT_DOUBLE_EQ(fromHex64(from[0]), 0.0);
  EXPECT_NEAR(fromHex64(from[1]), T / 10.0, 1e-9);
  EXPECT_NEAR(fromHex64(to[1]), 2 * T / 10.0, 1e-9);
  EXPECT_FALSE(column(episodes, "stats/action/mean").empty());

  const json tasks = readParquet((out / "meta/tasks.parquet").string(), skip);
  EXPECT_EQ(column(tasks, "task"), json({fx.log.task}));
  EXPECT_EQ(column(tasks, "task_index"), json({"0"}));
  const json stats = json::parse(slurp(out / "meta/stats.json"));
  EXPECT_EQ(stats["action"]["count"], json({2 * T}));
}

TEST(LeRobotV30Export, KilledExportResumesToTheSameBytes) {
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
  const fs::path whole = dir.path() / "whole", resumed = dir.path() / "resumed";
  auto command = [&](const fs::path& target) {
    return test::shellQuote(test::egotwinBinary()) + " export " + test::shellQuote(logs[0]) + " " +
           test::shellQuote(logs[1]) + " --robot r1pro_tesollo --fps 10 --cameras ego --embodiment both --out " +
           test::shellQuote(target.string());
  };
  ASSERT_EQ(test::run(command(whole), out), 0) << out;
  // SIGKILL once an episode is staged whole and before the dataset is.
  const std::string staged = (resumed / ".staging").string();
  const std::string kill_script =
      "(" + command(resumed) + " >/dev/null 2>&1 & pid=$!; while kill -0 $pid 2>/dev/null; do "
      "ls " + test::shellQuote(staged) + "/episode_00000[12]/episode.json >/dev/null 2>&1 && { kill -9 $pid; break; }; "
      "sleep 0.02; done; { wait $pid; } 2>/dev/null; ls " + test::shellQuote(staged) +
      "/*/episode.json 2>/dev/null | wc -l) 2>&1";
  test::run(kill_script, out);
  ASSERT_FALSE(out.empty());
  const std::string last = out.substr(out.find_last_of('\n', out.size() - 2) == std::string::npos
                                          ? 0
                                          : out.find_last_of('\n', out.size() - 2) + 1);
  const int killed_at = std::stoi(last);
  EXPECT_GE(killed_at, 2);
  EXPECT_LT(killed_at, 4) << "the export finished before the kill";
  EXPECT_FALSE(fs::exists(resumed / "meta/info.json")) << "meta/ appears only with the whole dataset";

  ASSERT_EQ(test::run(command(resumed), out), 0) << out;
  int rewritten = 0;
  for (std::size_t at = out.find(" episode(s)"); at != std::string::npos; at = out.find(" episode(s)", at + 1))
    rewritten += std::stoi(out.substr(out.rfind(": ", at) + 2));
  EXPECT_EQ(rewritten, 4 - killed_at) << out;

  const auto a = filesUnder(whole), b = filesUnder(resumed);
  EXPECT_EQ(a, b) << "no temporary or staged file left, no file missing";
  for (const auto& f : a) EXPECT_TRUE(slurp(whole / f) == slurp(resumed / f)) << f << " differs";

  // Run again on the finished dataset: nothing to do; more logs are refused.
  ASSERT_EQ(test::run(command(resumed), out), 0) << out;
  EXPECT_NE(out.find("whole already"), std::string::npos) << out;
}

TEST(DatasetMerge, IndependentExportsAppendInTheOrderGiven) {
  EGOTWIN_REQUIRE_EGL();
  const Fixture fx(1.0);
  const Timeline timeline(fx.log, 100);
  test::TempDir dir;
  exportBoth(fx, timeline, dir.path() / "a");
  exportBoth(fx, timeline, dir.path() / "b");
  const json summary = mergeDatasets({(dir.path() / "b").string(), (dir.path() / "a").string()},
                                     (dir.path() / "ab").string());
  EXPECT_EQ(summary["episodes"], 4);
  const fs::path ab = dir.path() / "ab";
  const json info = json::parse(slurp(ab / "meta/info.json"));
  const std::size_t T = 11;  // 1 s at 10 fps
  EXPECT_EQ(info["total_episodes"], 4);
  EXPECT_EQ(info["total_frames"], 4 * T);
  EXPECT_EQ(info["total_tasks"], 1);
  EXPECT_EQ(info["splits"]["train"], "0:4");
  std::string skip;
  const json second = readParquet((ab / "data/chunk-000/file-001.parquet").string(), skip);
  if (!skip.empty()) GTEST_SKIP() << skip;
  ASSERT_EQ(second["num_rows"], std::to_string(2 * T));
  EXPECT_EQ(column(second, "episode_index")[0], "2");
  EXPECT_EQ(column(second, "index")[0], std::to_string(2 * T));
  EXPECT_EQ(column(second, "task_index")[0], "0");
  const json episodes = readParquet((ab / "meta/episodes/chunk-000/file-000.parquet").string(), skip);
  EXPECT_EQ(column(episodes, "episode_index"), json({"0", "1", "2", "3"}));
  EXPECT_EQ(column(episodes, "data/file_index"), json({"0", "0", "1", "1"}));
  EXPECT_EQ(column(episodes, "paired_episode_index"), json({"1", "0", "3", "2"}));
  EXPECT_EQ(slurp(ab / "videos/observation.images.ego/chunk-000/file-001.mp4"),
            slurp(dir.path() / "a/videos/observation.images.ego/chunk-000/file-000.mp4"));
  const json stats = json::parse(slurp(ab / "meta/stats.json"));
  EXPECT_EQ(stats["action"]["count"], json({4 * T}));

  // Unlike datasets are refused, naming the field; nothing is left behind.
  {
    const render::EglContext context;
    DatasetExportOptions options;
    options.fps = 5;
    options.frame.cameras = {"ego", "right_wrist"};
    DatasetExport ds((dir.path() / "c").string(), fx.model, context, options);
    auto replay = fx.replay();
    ds.addLog(0, ExportSource{"short.jsonl", replay.get(), &timeline, nullptr, ""});
    ds.finish();
  }
  try {
    mergeDatasets({(dir.path() / "a").string(), (dir.path() / "c").string()}, (dir.path() / "ac").string());
    FAIL() << "merged datasets of other fps";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("'fps'"), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(dir.path() / "ac"));
  EXPECT_THROW(mergeDatasets({(dir.path() / "a").string()}, ab.string()), std::runtime_error) << "not empty";
}

// Three short logs of two tasks in a manifest (the third's task given
// there), exported whole and as 1, 2 and 4 shards (shard 0 of 4 gets no
// log), merged in an order other than the shards'.
TEST(DatasetMerge, ShardsJoinToTheSingleExportsBytes) {
  EGOTWIN_REQUIRE_EGL();
  test::TempDir dir;
  std::string manifest_text = "# three logs\n";
  const SynthScenario scenarios[] = {SynthScenario::kTomatoSorting, SynthScenario::kBoxing,
                                     SynthScenario::kTomatoSorting};
  for (int i = 0; i < 3; ++i) {
    SynthOptions o;
    o.scenario = scenarios[i];
    o.duration_s = 0.8;
    o.seed = unsigned(i + 1);
    const std::string name = "log " + std::to_string(i) + ".jsonl";  // a space: the manifest quotes it
    writeLog(synthesizeLog(o), (dir.path() / name).string());
    manifest_text += "\"" + name + "\"" + (i == 2 ? "  sort the tomatoes, given in the manifest" : "") + "\n";
  }
  std::ofstream(dir.path() / "manifest.txt") << manifest_text;
  auto exportCommand = [&](const std::string& out, const std::string& shard) {
    return "cd " + test::shellQuote(dir.path().string()) + " && " + test::shellQuote(test::egotwinBinary()) +
           " export --manifest manifest.txt --robot r1pro_tesollo --fps 10 --cameras ego --embodiment both --out " +
           test::shellQuote(out) + (shard.empty() ? "" : " --shard " + shard) + " 2>&1";
  };
  std::string out;
  {
    // A folder another export holds (its lock taken) is refused before anything in it is touched.
    fs::create_directories(dir.path() / "held");
    const int fd = ::open((dir.path() / "held/.egotwin-export.lock").c_str(), O_RDWR | O_CREAT, 0644);
    ASSERT_GE(fd, 0);
    ASSERT_EQ(::flock(fd, LOCK_EX), 0);
    std::ofstream(dir.path() / "held/x.part-1-1") << "a writer's temporary";
    EXPECT_NE(test::run(exportCommand("held", "0/2"), out), 0);
    EXPECT_NE(out.find("another egotwin export is writing"), std::string::npos) << out;
    EXPECT_TRUE(fs::exists(dir.path() / "held/x.part-1-1")) << "the other writer's temporary was removed";
    ::close(fd);
  }
  ASSERT_EQ(test::run(exportCommand("whole", ""), out), 0) << out;
  const fs::path whole = dir.path() / "whole";
  const auto files = filesUnder(whole);
  const json info = json::parse(slurp(whole / "meta/info.json"));
  EXPECT_EQ(info["total_episodes"], 6);
  EXPECT_EQ(info["total_tasks"], 3);

  for (std::size_t n : {1u, 2u, 4u}) {
    std::vector<std::string> shards;
    for (std::size_t i = 0; i < n; ++i) {
      const std::string name = "s" + std::to_string(n) + "-" + std::to_string(i);
      ASSERT_EQ(test::run(exportCommand(name, std::to_string(i) + "/" + std::to_string(n)), out), 0) << out;
      if (n == 4 && i == 0) {
        EXPECT_NE(out.find("(none)"), std::string::npos) << "shard 0 of 4 gets none of the 3 logs: " << out;
      }
      EXPECT_TRUE(fs::exists(dir.path() / name / "meta/egotwin_shard.json")) << name;
      EXPECT_FALSE(fs::exists(dir.path() / name / "meta/info.json")) << name << ": a shard is joined by the merge";
      shards.push_back((dir.path() / name).string());
    }
    std::reverse(shards.begin(), shards.end());  // any order
    if (n == 4) std::swap(shards[1], shards[2]);
    const fs::path merged = dir.path() / ("m" + std::to_string(n));
    const json summary = mergeDatasets(shards, merged.string());
    EXPECT_EQ(summary["episodes"], 6);
    EXPECT_EQ(filesUnder(merged), files) << n << " shards";
    for (const auto& f : files) EXPECT_TRUE(slurp(whole / f) == slurp(merged / f)) << n << " shards: " << f << " differs";
  }

  // A missing shard, a shard given twice and a shard of another export are
  // refused, naming them; nothing is left behind.
  auto refused = [&](const std::vector<std::string>& inputs, const std::string& says) {
    const fs::path target = dir.path() / "refused";
    try {
      mergeDatasets(inputs, target.string());
      ADD_FAILURE() << "merged " << inputs.size() << " folders";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find(says), std::string::npos) << e.what();
    }
    EXPECT_FALSE(fs::exists(target));
  };
  const std::string s0 = (dir.path() / "s2-0").string(), s1 = (dir.path() / "s2-1").string();
  refused({s0}, "shard(s) 1 of 2 missing");
  refused({s0, s0, s1}, "given twice");
  refused({s0, (dir.path() / "s4-1").string()}, "of 4");
  refused({s0, whole.string()}, "not both");
}

}  // namespace
}  // namespace egotwin::replay
