#include "replay/dataset/lerobot_writer.h"

#include <cmath>
#include <cstdio>
#include <fstream>
#include <stdexcept>

#include "twin/atomic_file.h"

namespace egotwin::replay {

namespace fs = std::filesystem;
using nlohmann::json;

namespace {

std::string padded(std::size_t v, int width) {
  char s[32];
  std::snprintf(s, sizeof s, "%0*zu", width, v);
  return s;
}

std::vector<std::string> readLines(const fs::path& p) {
  std::vector<std::string> lines;
  std::ifstream in(p);
  for (std::string line; std::getline(in, line);)
    if (!line.empty()) lines.push_back(line);
  return lines;
}

}  // namespace

fs::path leRobotParquetPath(const fs::path& root, std::size_t e) {
  return root / "data" / ("chunk-" + padded(e / kLeRobotChunkSize, 3)) / ("episode_" + padded(e, 6) + ".parquet");
}

fs::path leRobotVideoPath(const fs::path& root, std::size_t e, const std::string& camera) {
  return root / "videos" / ("chunk-" + padded(e / kLeRobotChunkSize, 3)) / videoFeatureKey(camera) /
         ("episode_" + padded(e, 6) + ".mp4");
}

EpisodeFiles leRobotV21Files(const fs::path& root, std::size_t episode, const std::vector<std::string>& cameras) {
  EpisodeFiles files{leRobotParquetPath(root, episode), {}};
  for (const auto& c : cameras) files.videos.push_back(leRobotVideoPath(root, episode, c));
  return files;
}

LeRobotEpisode::LeRobotEpisode(const EpisodeFiles& files, std::size_t index, std::size_t length, std::size_t first_index,
                               std::size_t task,
                               const ParquetSchema& schema, const std::vector<std::string>& cameras,
                               const std::vector<std::pair<int, int>>& sizes, const VideoCodec& codec, double fps)
    : index_(index), first_index_(first_index), task_(task), fps_(fps), cameras_(cameras) {
  ParquetWriteOptions po;
  po.metadata = {{"huggingface", huggingfaceFeatures(schema)}};
  parquet_ = std::make_unique<ParquetWriter>(files.parquet.string(), schema, po);
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    videos_.push_back(std::make_unique<Mp4Writer>(files.videos.at(c).string(), fps, codec));
    videos_.back()->open(sizes[c].first, sizes[c].second);
  }
  image_stats_.assign(cameras.size(), ImageColumn(length));
}

FeatureColumn& LeRobotEpisode::column(const std::string& name, StatType type, std::vector<std::size_t> shape) {
  auto it = stats_.find(name);
  if (it == stats_.end()) it = stats_.emplace(name, FeatureColumn(type, std::move(shape))).first;
  return it->second;
}

void LeRobotEpisode::append(std::size_t k, const EpisodeRow& r, float wrist_valid, const std::string& subtask,
                            const std::vector<const render::Image*>& images) {
  const float timestamp = static_cast<float>(static_cast<double>(k) / fps_);
  parquet_->appendRow({r.state, r.arm, r.action, r.tokens, wrist_valid, subtask, timestamp, std::int64_t(k),
                       std::int64_t(index_), std::int64_t(first_index_ + k), std::int64_t(task_)});
  // The columns as LeRobot 0.3.3's episode buffer holds them: float32
  // vectors, timestamps as the float64 frame_index / fps, int64 indices.
  const auto f32 = StatType::kFloat32, i64 = StatType::kInt64;
  column("observation.state", f32, {r.state.size()}).add(r.state.data());
  column("observation.arm_q", f32, {r.arm.size()}).add(r.arm.data());
  column("action", f32, {r.action.size()}).add(r.action.data());
  column("action.interleaved", f32, {2, r.tokens.size() / 2}).add(r.tokens.data());
  column("observation.wrist_valid", f32, {1}).add(&wrist_valid);
  column("timestamp", StatType::kFloat64, {}).add(double(k) / fps_);
  column("frame_index", i64, {}).add(double(k));
  column("episode_index", i64, {}).add(double(index_));
  column("index", i64, {}).add(double(first_index_ + k));
  column("task_index", i64, {}).add(double(task_));
  for (std::size_t c = 0; c < cameras_.size(); ++c) {
    videos_[c]->add(*images[c]);
    image_stats_[c].add(k, *images[c]);
  }
}

json LeRobotEpisode::finish(LeRobotStatsVersion version) {
  parquet_->close();
  for (auto& v : videos_) v->finish();
  json stats;
  for (std::size_t c = 0; c < cameras_.size(); ++c)
    stats[videoFeatureKey(cameras_[c])] = image_stats_[c].compute(version).toJson();
  for (const auto& [name, s] : stats_) stats[name] = s.compute(version).toJson();
  return stats;
}

void LeRobotMeta::load(const fs::path& root, const std::vector<std::string>& cameras,
                       const std::function<void(json record)>& kept) {
  const fs::path meta = root / "meta";
  if (!fs::exists(meta / "info.json")) return;
  const json info = json::parse(std::ifstream(meta / "info.json", std::ios::binary));
  const std::size_t n = info.at("total_episodes").get<std::size_t>();
  const auto lines = readLines(meta / "episodes.jsonl");
  const auto stats = readLines(meta / "episodes_stats.jsonl");
  if (lines.size() < n || stats.size() < n)
    throw std::runtime_error(root.string() + "/meta: info.json counts " + std::to_string(n) +
                             " episodes but episodes.jsonl or episodes_stats.jsonl has fewer");
  for (std::size_t e = 0; e < n; ++e) {
    json ep = json::parse(lines[e]);
    if (ep.at("episode_index").get<std::size_t>() != e)
      throw std::runtime_error(root.string() + "/meta/episodes.jsonl: line " + std::to_string(e + 1) +
                               " is not episode " + std::to_string(e));
    bool files = fs::exists(leRobotParquetPath(root, e));
    for (const auto& c : cameras) files = files && fs::exists(leRobotVideoPath(root, e, c));
    if (!files)
      throw std::runtime_error(root.string() + ": episode " + std::to_string(e) +
                               " is in meta/ but its files are missing; export into a new folder");
    kept(std::move(ep));
    episode_lines_.push_back(lines[e]);
    stats_lines_.push_back(stats[e]);
  }
}

void LeRobotMeta::addEpisode(const json& record, std::size_t index, const json& stats) {
  episode_lines_.push_back(record.dump());
  stats_lines_.push_back(json{{"episode_index", index}, {"stats", stats}}.dump());
}

void LeRobotMeta::write(const fs::path& root, const LeRobotInfo& about, const std::vector<std::string>& tasks,
                        std::size_t frames_total) const {
  std::string tasks_text, episodes_text, stats_text;
  for (std::size_t i = 0; i < tasks.size(); ++i)
    tasks_text += json{{"task_index", i}, {"task", tasks[i]}}.dump() + "\n";
  for (const auto& l : episode_lines_) episodes_text += l + "\n";
  for (const auto& l : stats_lines_) stats_text += l + "\n";
  const fs::path meta = root / "meta";
  twin::writeFileAtomically((meta / "tasks.jsonl").string(), tasks_text);
  twin::writeFileAtomically((meta / "episodes_stats.jsonl").string(), stats_text);
  twin::writeFileAtomically((meta / "episodes.jsonl").string(), episodes_text);
  const std::size_t n = episode_lines_.size();
  json info;
  info["codebase_version"] = "v2.1";
  info["robot_type"] = about.robot_type;
  info["total_episodes"] = n;
  info["total_frames"] = frames_total;
  info["total_tasks"] = tasks.size();
  info["total_videos"] = n * about.cameras;
  info["total_chunks"] = n == 0 ? 0 : (n - 1) / kLeRobotChunkSize + 1;
  info["chunks_size"] = kLeRobotChunkSize;
  info["fps"] = about.fps;
  info["splits"] = {{"train", "0:" + std::to_string(n)}};
  info["data_path"] = "data/chunk-{episode_chunk:03d}/episode_{episode_index:06d}.parquet";
  info["video_path"] = "videos/chunk-{episode_chunk:03d}/{video_key}/episode_{episode_index:06d}.mp4";
  info["features"] = about.features;
  twin::writeFileAtomically((meta / "info.json").string(), info.dump(4) + "\n");
}

}  // namespace egotwin::replay
