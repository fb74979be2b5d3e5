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

void FeatureStats::add(const float* v, std::size_t n) {
  if (min.empty()) {
    min.assign(n, INFINITY);
    max.assign(n, -INFINITY);
    sum.assign(n, 0);
    sumsq.assign(n, 0);
  }
  for (std::size_t i = 0; i < n; ++i) {
    min[i] = std::min(min[i], double(v[i]));
    max[i] = std::max(max[i], double(v[i]));
    sum[i] += v[i];
    sumsq[i] += double(v[i]) * v[i];
  }
  ++count;
}

void FeatureStats::addScalar(double v) {
  const float f = static_cast<float>(v);
  add(&f, 1);
}

json FeatureStats::toJson(std::size_t rows) const {
  json j;
  std::vector<double> mean(sum.size()), sd(sum.size());
  for (std::size_t i = 0; i < sum.size(); ++i) {
    mean[i] = sum[i] / double(count);
    sd[i] = std::sqrt(std::max(0.0, sumsq[i] / double(count) - mean[i] * mean[i]));
  }
  auto shaped = [rows](const std::vector<double>& v) {
    if (rows == 0 || v.size() % rows != 0) return json(v);
    json m = json::array();
    const std::size_t cols = v.size() / rows;
    for (std::size_t r = 0; r < rows; ++r)
      m.push_back(std::vector<double>(v.begin() + r * cols, v.begin() + (r + 1) * cols));
    return m;
  };
  j["min"] = shaped(min);
  j["max"] = shaped(max);
  j["mean"] = shaped(mean);
  j["std"] = shaped(sd);
  j["count"] = {count};
  return j;
}

void ImageStats::add(const render::Image& im) {
  std::array<int, 3> lo{255, 255, 255}, hi{0, 0, 0};
  std::array<std::uint64_t, 3> s{}, s2{};
  for (std::size_t i = 0; i + 2 < im.data.size(); i += 3)
    for (int c = 0; c < 3; ++c) {
      const int v = im.data[i + c];
      lo[c] = std::min(lo[c], v);
      hi[c] = std::max(hi[c], v);
      s[c] += v;
      s2[c] += std::uint64_t(v) * v;
    }
  for (int c = 0; c < 3; ++c) {
    min[c] = std::min(min[c], lo[c] / 255.0);
    max[c] = std::max(max[c], hi[c] / 255.0);
    sum[c] += s[c] / 255.0;
    sumsq[c] += s2[c] / (255.0 * 255.0);
  }
  pixels += im.data.size() / 3;
  ++frames;
}

json ImageStats::toJson() const {
  auto shaped = [](const std::array<double, 3>& v) {
    return json::array({{{v[0]}}, {{v[1]}}, {{v[2]}}});
  };
  std::array<double, 3> mean{}, sd{};
  for (int c = 0; c < 3; ++c) {
    mean[c] = sum[c] / double(pixels);
    sd[c] = std::sqrt(std::max(0.0, sumsq[c] / double(pixels) - mean[c] * mean[c]));
  }
  return {{"min", shaped(min)}, {"max", shaped(max)}, {"mean", shaped(mean)}, {"std", shaped(sd)},
          {"count", {frames}}};
}

EpisodeFiles leRobotV21Files(const fs::path& root, std::size_t episode, const std::vector<std::string>& cameras) {
  EpisodeFiles files{leRobotParquetPath(root, episode), {}};
  for (const auto& c : cameras) files.videos.push_back(leRobotVideoPath(root, episode, c));
  return files;
}

LeRobotEpisode::LeRobotEpisode(const EpisodeFiles& files, std::size_t index, std::size_t first_index,
                               std::size_t task, const ParquetSchema& schema, const std::vector<std::string>& cameras,
                               const std::vector<std::pair<int, int>>& sizes, const VideoCodec& codec, double fps)
    : index_(index), first_index_(first_index), task_(task), fps_(fps), cameras_(cameras) {
  ParquetWriteOptions po;
  po.metadata = {{"huggingface", huggingfaceFeatures(schema)}};
  parquet_ = std::make_unique<ParquetWriter>(files.parquet.string(), schema, po);
  for (std::size_t c = 0; c < cameras.size(); ++c) {
    videos_.push_back(std::make_unique<Mp4Writer>(files.videos.at(c).string(), fps, codec));
    videos_.back()->open(sizes[c].first, sizes[c].second);
  }
  image_stats_.resize(cameras.size());
}

void LeRobotEpisode::append(std::size_t k, const EpisodeRow& r, float wrist_valid, const std::string& subtask,
                            const std::vector<const render::Image*>& images) {
  const float timestamp = static_cast<float>(static_cast<double>(k) / fps_);
  parquet_->appendRow({r.state, r.arm, r.action, r.tokens, wrist_valid, subtask, timestamp, std::int64_t(k),
                       std::int64_t(index_), std::int64_t(first_index_ + k), std::int64_t(task_)});
  stats_["observation.state"].add(r.state.data(), r.state.size());
  stats_["observation.arm_q"].add(r.arm.data(), r.arm.size());
  stats_["action"].add(r.action.data(), r.action.size());
  stats_["action.interleaved"].add(r.tokens.data(), r.tokens.size());
  stats_["observation.wrist_valid"].add(&wrist_valid, 1);
  stats_["timestamp"].add(&timestamp, 1);
  stats_["frame_index"].addScalar(double(k));
  stats_["episode_index"].addScalar(double(index_));
  stats_["index"].addScalar(double(first_index_ + k));
  stats_["task_index"].addScalar(double(task_));
  for (std::size_t c = 0; c < cameras_.size(); ++c) {
    videos_[c]->add(*images[c]);
    image_stats_[c].add(*images[c]);
  }
}

json LeRobotEpisode::finish() {
  parquet_->close();
  for (auto& v : videos_) v->finish();
  json stats;
  for (std::size_t c = 0; c < cameras_.size(); ++c) stats[videoFeatureKey(cameras_[c])] = image_stats_[c].toJson();
  for (const auto& [name, s] : stats_) stats[name] = s.toJson(name == "action.interleaved" ? 2 : 0);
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
