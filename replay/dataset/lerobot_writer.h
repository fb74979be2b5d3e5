// LeRobot v2.1 datasets (what openpi reads; docs/datasets.md): the folder
// layout, one episode's files (a Parquet file and a video per camera) with
// the statistics episodes_stats.jsonl keeps, and meta/.
//
// Ports: in  per frame an EpisodeRow and one RGB image per camera;
//        out data/chunk-XXX/episode_NNNNNN.parquet,
//            videos/chunk-XXX/observation.images.<cam>/episode_NNNNNN.mp4,
//            meta/{info.json, episodes.jsonl, tasks.jsonl,
//            episodes_stats.jsonl}; each file written under a temporary
//            name and renamed when whole, info.json last.
// Called by the dataset export (replay/dataset/dataset_export.cc).
#pragma once

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <utility>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/image.h"
#include "replay/dataset/episode_features.h"
#include "replay/dataset/feature_stats.h"
#include "replay/dataset/parquet_writer.h"
#include "replay/dataset/video_writer.h"

namespace egotwin::replay {

inline constexpr std::size_t kLeRobotChunkSize = 1000;  // episodes per chunk folder (LeRobot's default)

std::filesystem::path leRobotParquetPath(const std::filesystem::path& root, std::size_t episode);
std::filesystem::path leRobotVideoPath(const std::filesystem::path& root, std::size_t episode,
                                       const std::string& camera);

// Where one episode's files go: v2.1 puts them in place
// (leRobotParquetPath, leRobotVideoPath), v3.0 stages them for joining
// (lerobot_v30_writer.h).
struct EpisodeFiles {
  std::filesystem::path parquet;
  std::vector<std::filesystem::path> videos;  // one per camera, in the cameras' order
};
EpisodeFiles leRobotV21Files(const std::filesystem::path& root, std::size_t episode,
                             const std::vector<std::string>& cameras);

// One episode being written: its Parquet file, a video per camera (both
// opened here) and its statistics.
class LeRobotEpisode {
 public:
  // `index`: the episode's; `length`: its frame count (which frames the
  // image statistics sample); `first_index`: the dataset-wide index of its
  // frame 0; `task`: its task_index. Throws std::runtime_error naming a
  // file that cannot be opened.
  LeRobotEpisode(const EpisodeFiles& files, std::size_t index, std::size_t length, std::size_t first_index,
                 std::size_t task,
                 const ParquetSchema& schema, const std::vector<std::string>& cameras,
                 const std::vector<std::pair<int, int>>& sizes, const VideoCodec& codec, double fps);

  // Frame k: its row and one image per camera, in the cameras' order.
  void append(std::size_t k, const EpisodeRow& r, float wrist_valid, const std::string& subtask,
              const std::vector<const render::Image*>& images);
  // Closes the files (renamed into place); returns the statistics by
  // feature, as LeRobot computes them: 0.3.3 for v2.1's
  // episodes_stats.jsonl, 0.6.1 for v3.0's episodes table.
  nlohmann::json finish(LeRobotStatsVersion version = LeRobotStatsVersion::kV21);

 private:
  std::size_t index_, first_index_, task_;
  double fps_;
  std::vector<std::string> cameras_;
  std::unique_ptr<ParquetWriter> parquet_;
  std::vector<std::unique_ptr<Mp4Writer>> videos_;
  FeatureColumn& column(const std::string& name, StatType type, std::vector<std::size_t> shape);
  std::map<std::string, FeatureColumn> stats_;
  std::vector<ImageColumn> image_stats_;
};

// What info.json says besides the episode counts.
struct LeRobotInfo {
  std::string robot_type;
  nlohmann::json fps;         // Hz: an integer when whole
  std::size_t cameras = 0;    // videos per episode
  nlohmann::json features;
};

// meta/: a line per whole episode in episodes.jsonl and episodes_stats.jsonl.
class LeRobotMeta {
 public:
  // What a resumed export keeps: the first total_episodes lines of each
  // file (a kill between the meta files can leave one more line); nothing
  // without meta/info.json. `kept` sees each kept episode's record, in
  // order. Throws std::runtime_error naming the folder when the lines
  // disagree with info.json or an episode's files are missing.
  void load(const std::filesystem::path& root, const std::vector<std::string>& cameras,
            const std::function<void(nlohmann::json record)>& kept);
  // A whole episode: its episodes.jsonl record and its statistics.
  void addEpisode(const nlohmann::json& record, std::size_t index, const nlohmann::json& stats);
  // The four files; info.json last, as the commit point a resume trusts.
  void write(const std::filesystem::path& root, const LeRobotInfo& info, const std::vector<std::string>& tasks,
             std::size_t frames_total) const;

 private:
  std::vector<std::string> episode_lines_, stats_lines_;
};

}  // namespace egotwin::replay
