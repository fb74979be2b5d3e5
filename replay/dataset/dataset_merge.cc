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
#include "replay/dataset/lerobot_v30_writer.h"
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


// ---- shards of one export ----

// One shard folder: its identity, its marker and its staged episodes.
struct Shard {
  fs::path root;
  json identity;  // without its "shard" field
  json marker;    // meta/egotwin_shard.json
  std::size_t index = 0, count = 0, first_episode = 0;
  std::vector<StagedEpisode> episodes;
};

bool isShard(const std::string& dir) { return fs::exists(fs::path(dir) / "meta" / "egotwin_shard.json"); }

Shard loadShard(const std::string& dir) {
  Shard s;
  s.root = dir;
  const fs::path id_file = s.root / "meta" / "egotwin_export.json", marker_file = s.root / "meta" / "egotwin_shard.json";
  s.identity = readJson(id_file);
  s.marker = readJson(marker_file);
  try {
    const json& shard = s.identity.at("shard");
    s.index = shard.at("index").get<std::size_t>();
    s.count = shard.at("count").get<std::size_t>();
    s.first_episode = shard.at("first_episode").get<std::size_t>();
  } catch (const json::exception& e) {
    throw std::runtime_error(id_file.string() + ": field 'shard' is not an egotwin shard's (" + e.what() + ")");
  }
  for (const char* field : {"index", "count", "first_episode"})
    if (s.marker.value(field, json()) != s.identity["shard"][field])
      throw std::runtime_error(marker_file.string() + ": field '" + field + "' differs from " + id_file.string());
  s.identity.erase("shard");
  std::size_t cameras = 0;
  try {
    cameras = s.identity.at("cameras").size();
  } catch (const json::exception&) {
    throw std::runtime_error(id_file.string() + ": field 'cameras' missing");
  }
  const std::size_t n = s.marker.value("episodes", std::size_t(0));
  for (std::size_t e = 0; e < n; ++e) {
    const fs::path ep = leRobotV30StagingDir(s.root, e) / "episode.json";
    if (!fs::exists(ep))
      throw std::runtime_error(s.root.string() + ": episode " + std::to_string(e) + " of " + std::to_string(n) +
                               " is not staged (" + ep.string() + " is missing)");
    s.episodes.push_back(stagedEpisodeFromJson(readJson(ep), ep, cameras));
  }
  return s;
}

// All N shards, each once, in shard order, their episodes contiguous.
std::vector<Shard> orderedShards(std::vector<Shard> shards) {
  const Shard& first = shards.front();
  for (const Shard& s : shards) {
    if (s.identity != first.identity)
      throw std::runtime_error(s.root.string() + ": a shard of another export than " + first.root.string() +
                               " (meta/egotwin_export.json differs)");
    if (s.count != first.count)
      throw std::runtime_error(s.root.string() + ": shard " + std::to_string(s.index) + " of " +
                               std::to_string(s.count) + ", but " + first.root.string() + " is one of " +
                               std::to_string(first.count));
  }
  std::vector<const Shard*> by_index(first.count, nullptr);
  for (const Shard& s : shards) {
    if (by_index[s.index])
      throw std::runtime_error("shard " + std::to_string(s.index) + " of " + std::to_string(s.count) +
                               " is given twice: " + by_index[s.index]->root.string() + " and " + s.root.string());
    by_index[s.index] = &s;
  }
  std::string missing;
  for (std::size_t i = 0; i < by_index.size(); ++i)
    if (!by_index[i]) missing += (missing.empty() ? "" : ", ") + std::to_string(i);
  if (!missing.empty())
    throw std::runtime_error("merge: shard(s) " + missing + " of " + std::to_string(first.count) +
                             " missing; give every shard's folder");
  std::vector<Shard> out;
  std::size_t next = 0;
  for (const Shard* s : by_index) {
    if (s->first_episode != next)
      throw std::runtime_error(s->root.string() + ": its episodes start at " + std::to_string(s->first_episode) +
                               ", the shards before it end at " + std::to_string(next));
    next += s->episodes.size();
    out.push_back(*s);
  }
  return out;
}

// Stages one shard episode under `root` as the single export would have:
// its rows' episode_index, index and task_index global, their statistics
// with them.
StagedEpisode restage(const Shard& shard, std::size_t local, std::size_t episode, std::size_t first_index,
                      std::size_t task, const std::vector<std::string>& cameras, const fs::path& root) {
  StagedEpisode s = shard.episodes[local];
  const fs::path from = leRobotV30StagingDir(shard.root, local), to = leRobotV30StagingDir(root, episode);
  fs::create_directories(to);
  const ParquetTable table = readParquet((from / "data.parquet").string());
  if (table.rows() != s.length)
    throw std::runtime_error((from / "data.parquet").string() + ": " + std::to_string(table.rows()) +
                             " rows, episode.json says " + std::to_string(s.length));
  const std::size_t ei = table.schema.indexOf("episode_index"), ii = table.schema.indexOf("index"),
                    ti = table.schema.indexOf("task_index");
  FeatureColumn episodes(StatType::kInt64, {}), indices(StatType::kInt64, {}), tasks(StatType::kInt64, {});
  {
    ParquetWriter out((to / "data.parquet").string(), table.schema, table.writeOptions());
    for (std::size_t r = 0; r < table.rows(); ++r) {
      std::vector<ParquetValue> row = table.row(r);
      row[ei] = std::int64_t(episode);
      row[ii] = std::int64_t(first_index + r);
      row[ti] = std::int64_t(task);
      out.appendRow(row);
      episodes.add(double(episode));
      indices.add(double(first_index + r));
      tasks.add(double(task));
    }
    out.close();
  }
  for (const auto& c : cameras) fs::copy_file(from / (c + ".mp4"), to / (c + ".mp4"));
  s.stats["episode_index"] = episodes.compute(LeRobotStatsVersion::kV30).toJson();
  s.stats["index"] = indices.compute(LeRobotStatsVersion::kV30).toJson();
  s.stats["task_index"] = tasks.compute(LeRobotStatsVersion::kV30).toJson();
  s.first_index = first_index;
  s.data_bytes = fs::file_size(to / "data.parquet");
  const std::size_t offset = episode - local;
  s.record["episode_index"] = episode;
  if (s.record.contains("paired_episode_index") && !s.record["paired_episode_index"].is_null())
    s.record["paired_episode_index"] = s.record["paired_episode_index"].get<std::size_t>() + offset;
  twin::writeFileAtomically((to / "episode.json").string(), stagedEpisodeJson(s).dump() + "\n");
  return s;
}

json mergeShards(const std::vector<std::string>& inputs, const fs::path& final_root, const fs::path& root,
                 const std::function<void(std::size_t, std::size_t)>& progress) {
  std::vector<Shard> loaded;
  for (const auto& dir : inputs) loaded.push_back(loadShard(dir));
  const std::vector<Shard> shards = orderedShards(std::move(loaded));
  const json& identity = shards.front().identity;
  const json& marker = shards.front().marker;
  const auto cameras = identity.at("cameras").get<std::vector<std::string>>();

  // Episodes in global order; tasks in order of first use, as one export numbers them.
  std::vector<std::string> tasks;
  std::size_t episode = 0, frames = 0, total = 0;
  for (const Shard& shard : shards) total += shard.episodes.size();
  ParquetSchema schema;
  for (const Shard& shard : shards)
    for (std::size_t e = 0; e < shard.episodes.size(); ++e, ++episode) {
      const json& record = shard.episodes[e].record;
      std::string text;
      try {
        text = record.at("tasks").at(0).get<std::string>();
      } catch (const json::exception&) {
        throw std::runtime_error((leRobotV30StagingDir(shard.root, e) / "episode.json").string() +
                                 ": field 'record.tasks' is not a list of one task");
      }
      auto pos = std::find(tasks.begin(), tasks.end(), text);
      if (pos == tasks.end()) pos = tasks.insert(tasks.end(), text);
      const StagedEpisode s =
          restage(shard, e, episode, frames, std::size_t(pos - tasks.begin()), cameras, root);
      if (episode == 0) schema = readParquet((leRobotV30StagingDir(root, 0) / "data.parquet").string()).schema;
      frames += s.length;
      if (progress) progress(episode + 1, total);
    }
  if (episode == 0) throw std::runtime_error("merge: the shards hold no episode");

  const LeRobotInfo info{marker.value("robot_type", ""), marker.at("fps"), cameras.size(), marker.at("features")};
  LeRobotV30Writer writer(root, schema, cameras, info.fps.get<double>(), info);
  writer.load([](const json&) {});
  writer.finish(tasks);
  twin::writeFileAtomically((root / "meta" / "egotwin_export.json").string(), identity.dump(2) + "\n");
  std::error_code ec;
  fs::remove(final_root, ec);  // an empty folder given as the destination
  fs::rename(root, final_root);
  return {{"episodes", episode}, {"frames", frames}, {"tasks", tasks.size()}, {"datasets", inputs.size()},
          {"shards", shards.front().count}, {"out", final_root.string()}};
}

}  // namespace

json mergeDatasets(const std::vector<std::string>& inputs, const std::string& out,
                   const std::function<void(std::size_t, std::size_t)>& progress) {
  if (inputs.empty()) throw std::invalid_argument("merge: no datasets given");
  std::error_code ec;
  if (fs::exists(out) && !fs::is_empty(out))
    throw std::runtime_error(out + " exists and is not empty; merge into a new folder");
  // Built beside its place, renamed when whole.
  const fs::path final_root = fs::absolute(out);
  const fs::path root = final_root.parent_path() / (final_root.filename().string() + ".part-" + std::to_string(getpid()));
  fs::remove_all(root, ec);

  const std::size_t shards = std::count_if(inputs.begin(), inputs.end(), isShard);
  if (shards > 0) {
    if (shards != inputs.size())
      throw std::runtime_error("merge: give either the shards of one export or finished exports, not both (" +
                               std::to_string(shards) + " of the " + std::to_string(inputs.size()) +
                               " folders are shards)");
    try {
      return mergeShards(inputs, final_root, root, progress);
    } catch (...) {
      fs::remove_all(root, ec);
      throw;
    }
  }

  std::vector<Source> sources;
  for (const auto& dir : inputs) {
    sources.push_back(loadSource(dir));
    checkAlike(sources.front(), sources.back());
  }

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
      if (progress) progress(stats.size(), sources.size());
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
