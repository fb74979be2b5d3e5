// Statistics of a LeRobot dataset's features as LeRobot itself computes them
// (lerobot src/lerobot/datasets/compute_stats.py): per episode, the way
// v2.1-era LeRobot (v0.3.3) fills episodes_stats.jsonl and the way v3.0
// LeRobot (v0.6.1) fills the episodes' stats columns, and the aggregation of
// episodes into meta/stats.json (aggregate_stats). docs/datasets.md.
//
// Ports: in  one episode's values, every frame of a numeric feature
//            (FeatureColumn) and the sampled RGB frames of a camera (ImageColumn);
//        out FeatureStatistics (min, max, mean, std, count, and for v3.0 the
//            quantiles q01 q10 q50 q90 q99), typed as LeRobot's NumPy arrays.
// Called by the LeRobot writers (replay/dataset/lerobot_writer.cc).
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/image.h"

namespace egotwin::replay {

// Whose computation: LeRobot 0.3.x (dataset format v2.1) or 0.4 and later (v3.0).
enum class LeRobotStatsVersion { kV21, kV30 };

// The NumPy dtype a statistic (or a column) has in LeRobot. int64 statistics
// are written as JSON integers; float32 ones as the float's exact value.
enum class StatType { kFloat32, kFloat64, kInt64 };

struct StatValue {
  StatType type = StatType::kFloat64;
  std::vector<double> values;  // row-major in FeatureStatistics::shape
};

// One feature's statistics, each shaped `shape`; count as LeRobot counts
// (frames, or sampled frames for an image).
struct FeatureStatistics {
  std::vector<std::size_t> shape;
  std::map<std::string, StatValue> stats;  // "min", "max", "mean", "std", "q01" ...
  std::int64_t count = 0;
  nlohmann::json toJson() const;
  // From toJson's (or LeRobot's) JSON: integers read as int64, the rest as
  // float64. Throws std::runtime_error naming `where` on a malformed entry.
  static FeatureStatistics fromJson(const nlohmann::json& j, const std::string& where);
};

// A numeric feature over one episode, every frame, kept whole: LeRobot's
// quantile histogram spans the episode's range, known only at its end.
class FeatureColumn {
 public:
  // `shape`: one frame's ({} for a scalar column such as frame_index).
  FeatureColumn(StatType type, std::vector<std::size_t> shape);
  void add(const float* v);  // one frame: the shape's product of values
  void add(double v);        // one frame of a scalar column
  std::size_t frames() const { return width_ == 0 ? 0 : values_.size() / width_; }
  // Throws std::logic_error for an empty column.
  FeatureStatistics compute(LeRobotStatsVersion version) const;

 private:
  FeatureStatistics computeV21() const;
  FeatureStatistics computeV30() const;
  StatType type_;
  std::vector<std::size_t> shape_;
  std::size_t width_;
  std::vector<double> values_;  // exact for float32 and int64 (|v| < 2^53)
};

// estimate_num_samples and sample_indices: which frames of an episode of
// `length` frames LeRobot reads for image statistics.
std::size_t leRobotImageSampleCount(std::size_t length);
std::vector<std::size_t> leRobotImageSampleIndices(std::size_t length);
// auto_downsample_height_width's stride (1: the image is kept whole).
int leRobotImageStride(int width, int height);

// A camera's RGB frames over one episode, reduced as they come: LeRobot
// samples the frames, takes every stride-th pixel of each and computes
// per-channel statistics on [0, 1], shaped (3, 1, 1).
class ImageColumn {
 public:
  explicit ImageColumn(std::size_t length);  // the episode's frame count
  bool wants(std::size_t k) const { return next_ < picks_.size() && picks_[next_] == k; }
  // Frame k (frames in order; a frame not sampled is skipped). Throws
  // std::invalid_argument when the size changes within the episode.
  void add(std::size_t k, const render::Image& im);
  // Throws std::logic_error unless every sampled frame came.
  FeatureStatistics compute(LeRobotStatsVersion version) const;

 private:
  std::vector<std::size_t> picks_;
  std::size_t next_ = 0, pixels_ = 0;
  int width_ = 0, height_ = 0;
  std::array<float, 3> sum32_{}, sumsq32_{};  // LeRobot 0.6.1 sums float32, row by row
  std::array<std::array<std::uint64_t, 256>, 3> histogram_{};
};

// aggregate_stats over a list of episodes' (or datasets') statistics:
// min of mins, max of maxes, count-weighted mean and quantiles, pooled
// variance. Throws std::invalid_argument for an empty list or shapes that differ.
FeatureStatistics aggregateStats(const std::vector<FeatureStatistics>& parts);
// meta/stats.json as LeRobot's recording leaves it: the first episode's
// statistics, then aggregate_stats of the running result and each next episode.
FeatureStatistics foldEpisodeStats(const std::vector<FeatureStatistics>& episodes);

// The same over whole statistics JSON ({feature: {min, max, ...}}), feature
// by feature over the parts that have it (aggregate_stats takes the union of
// the features): `fold` as a recording leaves meta/stats.json
// (foldEpisodeStats), else aggregate_stats over the parts at once (what
// LeRobot's aggregate_datasets does with datasets). Throws
// std::runtime_error naming the feature on a malformed entry.
nlohmann::json aggregateStatsJson(const std::vector<nlohmann::json>& parts, bool fold);

}  // namespace egotwin::replay
