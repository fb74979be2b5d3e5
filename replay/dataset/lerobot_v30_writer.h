// LeRobot v3.0 datasets (LeRobot 0.4 and later; docs/datasets.md): many
// episodes per file. The data of consecutive episodes shares
// data/chunk-XXX/file-XXX.parquet and each camera's frames share
// videos/<key>/chunk-XXX/file-XXX.mp4, each file capped in size; the
// episodes table meta/episodes/chunk-000/file-000.parquet points every
// episode at its rows (dataset_from/to_index), its files and its span of
// each video (from/to_timestamp), and holds its statistics.
//
// Each episode is first staged whole under .staging/episode_NNNNNN/ (its
// Parquet rows, a video per camera, episode.json last as the mark that it
// is whole). finish() then lays the episodes out into files by LeRobot's
// size rules, joins them (rows rewritten, videos joined without
// re-encoding: video_concat.h), writes meta/ (info.json last) and removes
// the staging. A killed export keeps its whole staged episodes; the files
// and meta/ are only ever written from them, so a resumed export gives the
// same bytes as an unbroken one.
//
// Ports: in  per episode a LeRobotEpisode's staged files and its record;
//        out data/, videos/, meta/{info.json, stats.json, tasks.parquet,
//            episodes/chunk-000/file-000.parquet}.
// Called by the dataset export (replay/dataset/dataset_export.cc).
#pragma once

#include <cstddef>
#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "replay/dataset/lerobot_writer.h"
#include "replay/dataset/parquet_writer.h"
#include "replay/dataset/video_writer.h"

namespace egotwin::replay {

// File size caps and files per chunk folder, LeRobot's defaults
// (DEFAULT_DATA_FILE_SIZE_IN_MB, DEFAULT_VIDEO_FILE_SIZE_IN_MB,
// DEFAULT_CHUNK_SIZE: lerobot v0.6.1, src/lerobot/datasets/utils.py).
struct LeRobotV30Limits {
  int data_file_mb = 100;  // MiB, typed int as LeRobot types it
  int video_file_mb = 200;
  std::size_t chunk_size = 1000;
};

// A file's place: data/chunk-<chunk>/file-<file>.parquet and alike.
struct ChunkFile {
  std::size_t chunk = 0, file = 0;
  bool operator==(const ChunkFile& o) const { return chunk == o.chunk && file == o.file; }
};
// The file after `at`: the next file, or file 0 of the next chunk once a
// chunk holds `chunk_size` files (update_chunk_file_indices, same source).
ChunkFile nextChunkFile(ChunkFile at, std::size_t chunk_size);
std::string chunkFileStem(ChunkFile at);  // "chunk-000/file-000"

std::filesystem::path leRobotV30DataPath(const std::filesystem::path& root, ChunkFile at);
std::filesystem::path leRobotV30VideoPath(const std::filesystem::path& root, const std::string& video_key,
                                          ChunkFile at);

// A whole staged episode, as its episode.json keeps it.
struct StagedEpisode {
  nlohmann::json record;  // episode_index, tasks, length and the export's own fields
  nlohmann::json stats;   // by feature
  std::size_t first_index = 0;  // the dataset-wide index of its frame 0
  std::size_t length = 0;
  std::uintmax_t data_bytes = 0;
  std::vector<std::uintmax_t> video_bytes;  // per camera
  std::vector<double> video_seconds;        // per camera, the segment's duration
};

struct EpisodeLayout;  // lerobot_v30_meta.h

// Where each staged episode goes, by LeRobot's rules for when a file is
// full (dataset_writer.py, _save_episode_data and _save_episode_video): the
// data starts a new file when the file's size plus its mean bytes per frame
// times the episode's frames reaches the cap, a camera's video when the
// file's size plus the episode's does; a file's size is the sum of its
// staged parts. Videos begin each file at 0 s, an episode where the one
// before it ends.
std::vector<EpisodeLayout> layOutEpisodes(const std::vector<StagedEpisode>& staged, std::size_t cameras,
                                          const LeRobotV30Limits& limits);

// The staging folder of episode `index` under a dataset root:
// .staging/episode_NNNNNN/ with data.parquet, <camera>.mp4 per camera and,
// last, episode.json.
std::filesystem::path leRobotV30StagingDir(const std::filesystem::path& root, std::size_t index);
// episode.json's content, and back; fromJson throws std::runtime_error naming `where`.
nlohmann::json stagedEpisodeJson(const StagedEpisode& s);
StagedEpisode stagedEpisodeFromJson(const nlohmann::json& j, const std::filesystem::path& where, std::size_t cameras);

class LeRobotV30Writer {
 public:
  LeRobotV30Writer(std::filesystem::path root, ParquetSchema schema, std::vector<std::string> cameras,
                   std::vector<std::pair<int, int>> sizes, VideoCodec codec, double fps, LeRobotInfo info,
                   LeRobotV30Limits limits = {});
  // A writer that only joins what lies staged under `root` already (`egotwin
  // merge` stages the episodes of shards there): no episode begins, so no
  // frame sizes or codec.
  LeRobotV30Writer(std::filesystem::path root, ParquetSchema schema, std::vector<std::string> cameras, double fps,
                   LeRobotInfo info, LeRobotV30Limits limits = {});

  // What a resumed export keeps, in episode order: a finished dataset's
  // episodes (from meta/), else the whole staged ones (a partly staged
  // episode and any joined file are removed). Throws std::runtime_error
  // naming the file when meta/ or the staging is not what this writer
  // writes.
  void load(const std::function<void(const nlohmann::json& record)>& kept);
  // Whether meta/ describes a finished dataset (load() said so).
  bool finished() const { return finished_; }

  // The files of episode `index` under the staging, open for frames
  // (several may be open at once: a log's robot and human episodes).
  std::unique_ptr<LeRobotEpisode> beginEpisode(std::size_t index, std::size_t length, std::size_t first_index,
                                               std::size_t task);
  // Closes the episode's files and writes its episode.json: it is whole.
  // Its statistics are LeRobot 0.6.1's (feature_stats.h). Episodes end in
  // index order (`record`'s episode_index).
  void endEpisode(LeRobotEpisode& episode, const nlohmann::json& record, std::size_t first_index,
                  std::size_t length);

  // Lays the staged episodes out, joins the files, writes meta/ (info.json
  // last) and removes the staging. `tasks` by task_index.
  void finish(const std::vector<std::string>& tasks);

 private:
  std::filesystem::path stagingDir(std::size_t episode) const;
  EpisodeFiles stagedFiles(std::size_t episode) const;

  std::filesystem::path root_;
  ParquetSchema schema_;
  std::vector<std::string> cameras_;
  std::vector<std::pair<int, int>> sizes_;
  VideoCodec codec_;
  double fps_;
  LeRobotInfo info_;
  LeRobotV30Limits limits_;
  std::vector<StagedEpisode> staged_;
  bool finished_ = false;
};

}  // namespace egotwin::replay
