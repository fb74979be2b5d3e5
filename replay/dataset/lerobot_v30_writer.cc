#include "replay/dataset/lerobot_v30_writer.h"

#include <cstdio>
#include <fstream>
#include <map>
#include <stdexcept>

#include "replay/dataset/episode_features.h"
#include "replay/dataset/feature_stats.h"
#include "replay/dataset/lerobot_v30_meta.h"
#include "replay/dataset/parquet_reader.h"
#include "replay/dataset/video_concat.h"
#include "twin/atomic_file.h"

namespace egotwin::replay {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

constexpr double kMiB = 1024.0 * 1024.0;  // LeRobot's get_file_size_in_mb divides by 1024**2

std::string padded(std::size_t v, int width) {
  char s[32];
  std::snprintf(s, sizeof s, "%0*zu", width, v);
  return s;
}

}  // namespace

StagedEpisode stagedEpisodeFromJson(const json& j, const fs::path& where, std::size_t cameras) {
  try {
    StagedEpisode s;
    s.record = j.at("record");
    s.stats = j.at("stats");
    s.first_index = j.at("first_index").get<std::size_t>();
    s.length = j.at("length").get<std::size_t>();
    s.data_bytes = j.at("data_bytes").get<std::uintmax_t>();
    s.video_bytes = j.at("video_bytes").get<std::vector<std::uintmax_t>>();
    s.video_seconds = j.at("video_seconds").get<std::vector<double>>();
    if (s.video_bytes.size() != cameras || s.video_seconds.size() != cameras)
      throw std::runtime_error("one video per camera expected");
    return s;
  } catch (const std::exception& e) {
    throw std::runtime_error(where.string() + ": not a staged episode of this export (" + e.what() + ")");
  }
}

json stagedEpisodeJson(const StagedEpisode& s) {
  return {{"record", s.record},         {"stats", s.stats},
          {"first_index", s.first_index}, {"length", s.length},
          {"data_bytes", s.data_bytes},   {"video_bytes", s.video_bytes},
          {"video_seconds", s.video_seconds}};
}

fs::path leRobotV30StagingDir(const fs::path& root, std::size_t e) {
  return root / ".staging" / ("episode_" + padded(e, 6));
}

ChunkFile nextChunkFile(ChunkFile at, std::size_t chunk_size) {
  if (at.file + 1 >= chunk_size) return {at.chunk + 1, 0};
  return {at.chunk, at.file + 1};
}

std::string chunkFileStem(ChunkFile at) { return "chunk-" + padded(at.chunk, 3) + "/file-" + padded(at.file, 3); }

fs::path leRobotV30DataPath(const fs::path& root, ChunkFile at) {
  return root / "data" / (chunkFileStem(at) + ".parquet");
}

fs::path leRobotV30VideoPath(const fs::path& root, const std::string& video_key, ChunkFile at) {
  return root / "videos" / video_key / (chunkFileStem(at) + ".mp4");
}

LeRobotV30Writer::LeRobotV30Writer(fs::path root, ParquetSchema schema, std::vector<std::string> cameras,
                                   std::vector<std::pair<int, int>> sizes, VideoCodec codec, double fps,
                                   LeRobotInfo info, LeRobotV30Limits limits)
    : root_(std::move(root)),
      schema_(std::move(schema)),
      cameras_(std::move(cameras)),
      sizes_(std::move(sizes)),
      codec_(std::move(codec)),
      fps_(fps),
      info_(std::move(info)),
      limits_(limits) {
  if (!(limits_.data_file_mb > 0) || !(limits_.video_file_mb > 0) || limits_.chunk_size == 0)
    throw std::invalid_argument("LeRobot v3.0: file size caps and files per chunk must be positive");
}

LeRobotV30Writer::LeRobotV30Writer(fs::path root, ParquetSchema schema, std::vector<std::string> cameras, double fps,
                                   LeRobotInfo info, LeRobotV30Limits limits)
    : LeRobotV30Writer(std::move(root), std::move(schema), std::move(cameras), {}, VideoCodec{}, fps, std::move(info),
                       limits) {}

fs::path LeRobotV30Writer::stagingDir(std::size_t e) const { return leRobotV30StagingDir(root_, e); }

EpisodeFiles LeRobotV30Writer::stagedFiles(std::size_t e) const {
  EpisodeFiles files{stagingDir(e) / "data.parquet", {}};
  for (const auto& c : cameras_) files.videos.push_back(stagingDir(e) / (c + ".mp4"));
  return files;
}

void LeRobotV30Writer::load(const std::function<void(const json& record)>& kept) {
  const fs::path info_file = root_ / "meta" / "info.json";
  const fs::path records_file = root_ / "meta" / "egotwin_episodes.jsonl";
  std::error_code ec;
  if (fs::exists(info_file) && fs::exists(records_file)) {
    // A finished dataset: its episodes are the records meta/ describes.
    const json info = readMetaJson(info_file);
    if (info.value("codebase_version", "") != "v3.0")
      throw std::runtime_error(info_file.string() + ": codebase_version is not v3.0");
    const std::size_t n = info.at("total_episodes").get<std::size_t>();
    std::ifstream in(records_file);
    std::size_t line_no = 0;
    for (std::string line; line_no < n && std::getline(in, line);) {
      ++line_no;
      try {
        kept(layoutFromJson(json::parse(line), cameras_.size()).record);
      } catch (const std::exception& e) {
        throw std::runtime_error(records_file.string() + ":" + std::to_string(line_no) + ": " + e.what());
      }
    }
    if (line_no != n)
      throw std::runtime_error(records_file.string() + ": " + std::to_string(line_no) + " episodes, info.json counts " +
                               std::to_string(n));
    fs::remove_all(root_ / ".staging", ec);
    finished_ = true;
    return;
  }
  // Unfinished: the joined files are written from the staging again.
  for (const char* dir : {"data", "videos", "meta/episodes"}) fs::remove_all(root_ / dir, ec);
  for (const char* file : {"meta/tasks.parquet", "meta/stats.json", "meta/info.json", "meta/egotwin_episodes.jsonl"})
    fs::remove(root_ / file, ec);
  std::size_t e = 0;
  for (; fs::exists(stagingDir(e) / "episode.json"); ++e) {
    staged_.push_back(stagedEpisodeFromJson(readMetaJson(stagingDir(e) / "episode.json"), stagingDir(e) / "episode.json",
                                     cameras_.size()));
    kept(staged_.back().record);
  }
  // Anything after the first unfinished episode is written again.
  if (fs::is_directory(root_ / ".staging"))
    for (const auto& entry : fs::directory_iterator(root_ / ".staging")) {
      const std::string name = entry.path().filename().string();
      bool keep = false;
      for (std::size_t k = 0; k < e && !keep; ++k) keep = name == stagingDir(k).filename().string();
      if (!keep) fs::remove_all(entry.path(), ec);
    }
}

std::unique_ptr<LeRobotEpisode> LeRobotV30Writer::beginEpisode(std::size_t index, std::size_t length,
                                                               std::size_t first_index, std::size_t task) {
  if (finished_) throw std::logic_error(root_.string() + ": the dataset is finished; merge exports instead");
  if (sizes_.size() != cameras_.size()) throw std::logic_error("LeRobot v3.0: a writer that only joins begins no episode");
  if (index < staged_.size())
    throw std::logic_error("LeRobot v3.0: episode " + std::to_string(index) + " is staged already");
  std::error_code ec;
  fs::remove_all(stagingDir(index), ec);
  return std::make_unique<LeRobotEpisode>(stagedFiles(index), index, length, first_index, task, schema_, cameras_,
                                          sizes_, codec_, fps_);
}

void LeRobotV30Writer::endEpisode(LeRobotEpisode& episode, const json& record, std::size_t first_index,
                                  std::size_t length) {
  const std::size_t index = record.at("episode_index").get<std::size_t>();
  if (index != staged_.size())
    throw std::logic_error("LeRobot v3.0: episode " + std::to_string(index) + " ended before episode " +
                           std::to_string(staged_.size()));
  StagedEpisode s;
  s.record = record;
  s.stats = episode.finish(LeRobotStatsVersion::kV30);
  s.first_index = first_index;
  s.length = length;
  const EpisodeFiles files = stagedFiles(staged_.size());
  s.data_bytes = fs::file_size(files.parquet);
  for (const auto& v : files.videos) {
    s.video_bytes.push_back(fs::file_size(v));
    s.video_seconds.push_back(probeMp4(v.string()).seconds);
  }
  twin::writeFileAtomically((stagingDir(staged_.size()) / "episode.json").string(), stagedEpisodeJson(s).dump() + "\n");
  staged_.push_back(std::move(s));
}

std::vector<EpisodeLayout> layOutEpisodes(const std::vector<StagedEpisode>& staged, std::size_t cameras,
                                          const LeRobotV30Limits& limits) {
  std::vector<EpisodeLayout> out(staged.size());
  ChunkFile data{};
  double data_bytes = 0, data_frames = 0;
  for (std::size_t e = 0; e < staged.size(); ++e) {
    const StagedEpisode& s = staged[e];
    if (data_frames > 0 && (data_bytes + data_bytes / data_frames * double(s.length)) / kMiB >= limits.data_file_mb) {
      data = nextChunkFile(data, limits.chunk_size);
      data_bytes = data_frames = 0;
    }
    out[e].record = s.record;
    out[e].stats = s.stats;
    out[e].data = data;
    out[e].from_index = s.first_index;
    out[e].to_index = s.first_index + s.length;
    data_bytes += double(s.data_bytes);
    data_frames += double(s.length);
  }
  for (std::size_t c = 0; c < cameras; ++c) {
    ChunkFile video{};
    double bytes = 0, seconds = 0;
    bool any = false;
    for (std::size_t e = 0; e < staged.size(); ++e) {
      const StagedEpisode& s = staged[e];
      if (any && (bytes + double(s.video_bytes[c])) / kMiB >= limits.video_file_mb) {
        video = nextChunkFile(video, limits.chunk_size);
        bytes = seconds = 0;
      }
      out[e].videos.push_back(video);
      out[e].from_timestamp.push_back(seconds);
      seconds += s.video_seconds[c];
      out[e].to_timestamp.push_back(seconds);
      bytes += double(s.video_bytes[c]);
      any = true;
    }
  }
  return out;
}

void LeRobotV30Writer::finish(const std::vector<std::string>& tasks) {
  if (finished_) return;
  const std::vector<EpisodeLayout> layout = layOutEpisodes(staged_, cameras_.size(), limits_);

  // Data: each file's rows, episode after episode.
  ParquetWriteOptions po;
  po.metadata = {{"huggingface", huggingfaceFeatures(schema_)}};
  for (std::size_t e = 0; e < layout.size();) {
    const ChunkFile at = layout[e].data;
    ParquetWriter file(leRobotV30DataPath(root_, at).string(), schema_, po);
    for (; e < layout.size() && layout[e].data == at; ++e) {
      const ParquetTable rows = readParquet(stagedFiles(e).parquet.string());
      for (std::size_t r = 0; r < rows.rows(); ++r) file.appendRow(rows.row(r));
    }
    file.close();
  }
  // Videos: each file's episodes joined in order.
  for (std::size_t c = 0; c < cameras_.size(); ++c) {
    const std::string key = videoFeatureKey(cameras_[c]);
    for (std::size_t e = 0; e < layout.size();) {
      const ChunkFile at = layout[e].videos[c];
      std::vector<std::string> parts;
      for (; e < layout.size() && layout[e].videos[c] == at; ++e) parts.push_back(stagedFiles(e).videos[c].string());
      concatenateMp4(parts, leRobotV30VideoPath(root_, key, at).string());
    }
  }

  LeRobotV30Meta meta;
  meta.info = info_;
  meta.cameras = cameras_;
  meta.limits = limits_;
  meta.tasks = tasks;
  meta.episodes = layout;
  std::vector<json> per_episode;
  for (const auto& s : staged_) per_episode.push_back(s.stats);
  meta.stats = aggregateStatsJson(per_episode, /*fold=*/true);  // as a LeRobot recording leaves it
  writeLeRobotV30Meta(root_, meta);
  std::error_code ec;
  fs::remove_all(root_ / ".staging", ec);
  finished_ = true;
}

}  // namespace egotwin::replay
