#include "replay/dataset/dataset_merge.h"

#include <unistd.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <stdexcept>

#include "replay/dataset/episode_features.h"
#include "replay/dataset/feature_stats.h"
#include "replay/dataset/lerobot_v30_meta.h"
#include "replay/dataset/parquet_reader.h"
#include "replay/dataset/parquet_writer.h"
#include "twin/atomic_file.h"

namespace egotwin::replay {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

json readJson(const fs::path& p) { return readMetaJson(p, "is this a LeRobot v3.0 export of egotwin?"); }

// One input dataset, as its meta/ describes it.
struct Source {
  fs::path root;
  json info, identity;
  std::vector<std::string> cameras;  // from the identity, in video order
  std::vector<EpisodeLayout> episodes;
  json stats;
  long long first_episode = -1;  // a shard's recorded global index of its episode 0; -1: not a shard
};

Source loadSource(const std::string& dir) {
  Source s;
  s.root = dir;
  const fs::path meta = s.root / "meta";
  s.info = readJson(meta / "info.json");
  if (s.info.value("codebase_version", "") != "v3.0")
    throw std::runtime_error((meta / "info.json").string() + ": codebase_version is " +
                             s.info.value("codebase_version", "absent") + ", not v3.0; merge takes v3.0 exports");
  s.identity = readJson(meta / "egotwin_export.json");
  try {
    s.cameras = s.identity.at("cameras").get<std::vector<std::string>>();
  } catch (const json::exception&) {
    throw std::runtime_error((meta / "egotwin_export.json").string() + ": field 'cameras' missing or not a list");
  }
  if (s.identity.contains("shard")) s.first_episode = s.identity["shard"].value("first_episode", -1LL);
  std::ifstream in(meta / "egotwin_episodes.jsonl");
  if (!in) throw std::runtime_error((meta / "egotwin_episodes.jsonl").string() + ": cannot read");
  std::size_t line_no = 0;
  for (std::string line; std::getline(in, line);) {
    ++line_no;
    if (line.empty()) continue;
    try {
      s.episodes.push_back(layoutFromJson(json::parse(line), s.cameras.size()));
    } catch (const std::exception& e) {
      throw std::runtime_error((meta / "egotwin_episodes.jsonl").string() + ":" + std::to_string(line_no) + ": " +
                               e.what());
    }
  }
  const auto n = s.info.at("total_episodes").get<std::size_t>();
  if (s.episodes.size() != n)
    throw std::runtime_error((meta / "egotwin_episodes.jsonl").string() + ": " + std::to_string(s.episodes.size()) +
                             " episodes, info.json counts " + std::to_string(n));
  s.stats = readJson(meta / "stats.json");
  return s;
}

void checkAlike(const Source& first, const Source& other) {
  for (const char* field : {"fps", "robot_type", "features"})
    if (first.info.value(field, json()) != other.info.value(field, json()))
      throw std::runtime_error((other.root / "meta/info.json").string() + ": field '" + field + "' differs from " +
                               (first.root / "meta/info.json").string() + "'s; only alike datasets merge");
  if (first.cameras != other.cameras)
    throw std::runtime_error((other.root / "meta/egotwin_export.json").string() + ": other cameras than " +
                             first.root.string());
}

// Shards of one export in their recorded order, checked to be contiguous;
// independent exports as given.
std::vector<Source> ordered(std::vector<Source> sources) {
  const bool shards = std::all_of(sources.begin(), sources.end(), [](const Source& s) { return s.first_episode >= 0; });
  if (!shards) return sources;
  auto sans_shard = [](json id) {
    id.erase("shard");
    return id;
  };
  for (const auto& s : sources)
    if (sans_shard(s.identity) != sans_shard(sources[0].identity))
      throw std::runtime_error(s.root.string() + ": a shard of another export than " + sources[0].root.string());
  std::stable_sort(sources.begin(), sources.end(),
                   [](const Source& a, const Source& b) { return a.first_episode < b.first_episode; });
  long long next = 0;
  for (const auto& s : sources) {
    if (s.first_episode != next)
      throw std::runtime_error(s.root.string() + ": its shard starts at episode " + std::to_string(s.first_episode) +
                               ", expected " + std::to_string(next) + " (a shard is missing or given twice)");
    next += static_cast<long long>(s.episodes.size());
  }
  return sources;
}

// Rewrites one data file's episode_index, index and task_index columns.
void copyDataFile(const fs::path& from, const fs::path& to, std::size_t episode_offset, std::size_t frame_offset,
                  const std::vector<std::int64_t>& task_map) {
  const ParquetTable table = readParquet(from.string());
  const std::size_t e = table.schema.indexOf("episode_index"), i = table.schema.indexOf("index"),
                    t = table.schema.indexOf("task_index");
  ParquetWriter out(to.string(), table.schema, table.writeOptions());
  for (std::size_t r = 0; r < table.rows(); ++r) {
    std::vector<ParquetValue> row = table.row(r);
    row[e] = std::get<std::int64_t>(row[e]) + std::int64_t(episode_offset);
    row[i] = std::get<std::int64_t>(row[i]) + std::int64_t(frame_offset);
    const auto old_task = std::get<std::int64_t>(row[t]);
    if (old_task < 0 || std::size_t(old_task) >= task_map.size())
      throw std::runtime_error(from.string() + ": task_index " + std::to_string(old_task) + " is not in meta/tasks");
    row[t] = task_map[std::size_t(old_task)];
    out.appendRow(row);
  }
  out.close();
}

}  // namespace

json mergeDatasets(const std::vector<std::string>& inputs, const std::string& out) {
  if (inputs.empty()) throw std::invalid_argument("merge: no datasets given");
  std::error_code ec;
  if (fs::exists(out) && !fs::is_empty(out))
    throw std::runtime_error(out + " exists and is not empty; merge into a new folder");
  std::vector<Source> sources;
  for (const auto& dir : inputs) {
    sources.push_back(loadSource(dir));
    checkAlike(sources.front(), sources.back());
  }
  sources = ordered(std::move(sources));

  // Built beside its place, renamed when whole.
  const fs::path final_root = fs::absolute(out);
  const fs::path root = final_root.parent_path() / (final_root.filename().string() + ".part-" + std::to_string(getpid()));
  fs::remove_all(root, ec);
  LeRobotV30Meta merged;
  const Source& first = sources.front();
  merged.info = LeRobotInfo{first.info.value("robot_type", ""), first.info.at("fps"), first.cameras.size(),
                            first.info.at("features")};
  merged.cameras = first.cameras;
  merged.limits.chunk_size = first.info.value("chunks_size", merged.limits.chunk_size);
  merged.limits.data_file_mb = first.info.value("data_files_size_in_mb", merged.limits.data_file_mb);
  merged.limits.video_file_mb = first.info.value("video_files_size_in_mb", merged.limits.video_file_mb);
  std::vector<json> stats;
  ChunkFile next_data{};
  std::vector<ChunkFile> next_video(first.cameras.size());
  bool any_data = false;
  std::size_t episode_offset = 0, frame_offset = 0;
  try {
    for (const Source& s : sources) {
      // Tasks merged by text, in order of first appearance; this source's
      // task_index mapped to the merged one.
      std::vector<std::int64_t> task_map;
      const fs::path tasks_file = s.root / "meta" / "tasks.parquet";
      const ParquetTable task_table = readParquet(tasks_file.string());
      const std::size_t ti = task_table.schema.indexOf("task_index"), tt = task_table.schema.indexOf("task");
      for (std::size_t r = 0; r < task_table.rows(); ++r) {
        const std::vector<ParquetValue> row = task_table.row(r);
        const auto index = std::get<std::int64_t>(row[ti]);
        const std::string& text = std::get<std::string>(row[tt]);
        if (index < 0 || index > 1000000)
          throw std::runtime_error(tasks_file.string() + ": task_index " + std::to_string(index) + " out of range");
        auto pos = std::find(merged.tasks.begin(), merged.tasks.end(), text);
        if (pos == merged.tasks.end()) pos = merged.tasks.insert(merged.tasks.end(), text);
        if (std::size_t(index) >= task_map.size()) task_map.resize(std::size_t(index) + 1, -1);
        task_map[std::size_t(index)] = pos - merged.tasks.begin();
      }
      // Each input file becomes the merged dataset's next file.
      std::map<std::pair<std::size_t, std::size_t>, ChunkFile> data_files;
      std::vector<std::map<std::pair<std::size_t, std::size_t>, ChunkFile>> video_files(s.cameras.size());
      for (const EpisodeLayout& ep : s.episodes) {
        const auto key = std::make_pair(ep.data.chunk, ep.data.file);
        if (!data_files.count(key)) {
          if (any_data) next_data = nextChunkFile(next_data, merged.limits.chunk_size);
          any_data = true;
          data_files[key] = next_data;
          copyDataFile(leRobotV30DataPath(s.root, ep.data), leRobotV30DataPath(root, next_data), episode_offset,
                       frame_offset, task_map);
        }
        for (std::size_t c = 0; c < s.cameras.size(); ++c) {
          const auto vkey = std::make_pair(ep.videos[c].chunk, ep.videos[c].file);
          if (video_files[c].count(vkey)) continue;
          const bool fresh = merged.episodes.empty() && video_files[c].empty();
          if (!fresh) next_video[c] = nextChunkFile(next_video[c], merged.limits.chunk_size);
          video_files[c][vkey] = next_video[c];
          const std::string key_name = videoFeatureKey(s.cameras[c]);
          const fs::path to = leRobotV30VideoPath(root, key_name, next_video[c]);
          fs::create_directories(to.parent_path());
          fs::copy_file(leRobotV30VideoPath(s.root, key_name, ep.videos[c]), to);
        }
      }
      for (EpisodeLayout ep : s.episodes) {
        ep.data = data_files.at({ep.data.chunk, ep.data.file});
        for (std::size_t c = 0; c < s.cameras.size(); ++c)
          ep.videos[c] = video_files[c].at({ep.videos[c].chunk, ep.videos[c].file});
        ep.from_index += frame_offset;
        ep.to_index += frame_offset;
        ep.record["episode_index"] = ep.record.at("episode_index").get<std::size_t>() + episode_offset;
        if (ep.record.contains("paired_episode_index") && !ep.record["paired_episode_index"].is_null())
          ep.record["paired_episode_index"] = ep.record["paired_episode_index"].get<std::size_t>() + episode_offset;
        merged.episodes.push_back(std::move(ep));
      }
      stats.push_back(s.stats);
      episode_offset += s.episodes.size();
      for (const auto& ep : s.episodes) frame_offset += ep.to_index - ep.from_index;
    }
    merged.stats = aggregateStatsJson(stats, /*fold=*/false);  // aggregate_datasets' aggregate_stats
    json identity = first.identity;
    identity.erase("shard");
    identity["merged_from"] = inputs;
    twin::writeFileAtomically((root / "meta" / "egotwin_export.json").string(), identity.dump(2) + "\n");
    writeLeRobotV30Meta(root, merged);
    fs::remove(final_root, ec);  // an empty folder given as the destination
    fs::rename(root, final_root);
  } catch (...) {
    fs::remove_all(root, ec);
    throw;
  }
  return {{"episodes", merged.episodes.size()}, {"frames", frame_offset}, {"tasks", merged.tasks.size()},
          {"datasets", inputs.size()}, {"out", out}};
}

}  // namespace egotwin::replay
