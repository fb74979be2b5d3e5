// meta/ of a LeRobot v3.0 dataset: info.json, stats.json, tasks.parquet
// and the episodes table meta/episodes/chunk-000/file-000.parquet, written
// from where each episode's rows and frames lie; and read back (for a
// resumed export and `egotwin merge`). Facts from lerobot v0.6.1,
// src/lerobot/datasets/{utils,io_utils,dataset_metadata,dataset_writer}.py
// (docs/datasets.md cites them by field).
//
// Ports: in  the episodes' layout records, the tasks, info.json's fields;
//        out the four files, each written under a temporary name and
//            renamed when whole, info.json last.
// Called by the v3.0 writer (lerobot_v30_writer.h) and the merge
// (dataset_merge.h).
#pragma once

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "replay/dataset/lerobot_v30_writer.h"
#include "replay/dataset/lerobot_writer.h"

namespace egotwin::replay {

// One row of the episodes table.
struct EpisodeLayout {
  nlohmann::json record;  // episode_index, tasks, length and the export's own fields
  nlohmann::json stats;   // by feature: {min, max, mean, std, count, q01 ...}
  ChunkFile data;
  std::size_t from_index = 0, to_index = 0;  // dataset_from_index, dataset_to_index
  std::vector<ChunkFile> videos;             // per camera
  std::vector<double> from_timestamp, to_timestamp;  // s, per camera
};

struct LeRobotV30Meta {
  LeRobotInfo info;
  std::vector<std::string> cameras;  // video keys are videoFeatureKey(camera)
  LeRobotV30Limits limits;
  std::vector<std::string> tasks;    // by task_index
  std::vector<EpisodeLayout> episodes;
  nlohmann::json stats;              // meta/stats.json: the episodes' aggregated
};

// The export's own copy of an episode's row, one line of
// meta/egotwin_episodes.jsonl: what a resumed export and `egotwin merge`
// read back (the episodes table is LeRobot's). Throws std::runtime_error
// naming the field that is missing or mistyped.
nlohmann::json layoutToJson(const EpisodeLayout& ep);
EpisodeLayout layoutFromJson(const nlohmann::json& j, std::size_t cameras);

// A JSON file of meta/ (or the staging), parsed. Throws std::runtime_error
// naming the file when it cannot be read (adding `hint`) or is not JSON.
nlohmann::json readMetaJson(const std::filesystem::path& path, const std::string& hint = "");

// Writes meta/ under `root`: egotwin_episodes.jsonl, tasks.parquet, the
// episodes table, stats.json, then info.json, the commit point.
void writeLeRobotV30Meta(const std::filesystem::path& root, const LeRobotV30Meta& meta);

// info.json as v3.0 defines it (codebase_version "v3.0").
nlohmann::json leRobotV30Info(const LeRobotV30Meta& meta);

}  // namespace egotwin::replay
