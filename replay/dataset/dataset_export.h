// Training datasets from replayed logs: LeRobot v2.1 (what openpi reads) or
// ALOHA-style HDF5, one episode per log and embodiment, the robot twin and
// the human view of the same log paired by episode metadata
// (docs/datasets.md).
//
// Ports: in  per log a Replay, its Timeline and task scene; an EGL context;
//            DatasetExportOptions (format, fps, cameras, embodiments);
//        out LeRobot: meta/{info.json, episodes.jsonl, tasks.jsonl,
//            episodes_stats.jsonl}, data/chunk-000/episode_NNNNNN.parquet,
//            videos/chunk-000/observation.images.<cam>/episode_NNNNNN.mp4;
//            ALOHA: episode_N.hdf5. Every file written under a temporary
//            name and renamed when whole; meta/ rewritten after each whole
//            episode, so it only ever describes whole episodes.
// Called by `egotwin export` and egotwin-bench export.
#pragma once

#include <cstddef>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "render/egl_context.h"
#include "replay/dataset/dataset_choices.h"
#include "replay/dataset/export_manifest.h"
#include "replay/dataset/render_job.h"
#include "replay/pipeline/replay_engine.h"
#include "replay/log/timeline.h"
#include "twin/task_scene.h"

namespace egotwin::replay {

struct DatasetExportOptions {
  DatasetFormat format = DatasetFormat::kLeRobot;
  double fps = 30;  // Hz, of the dataset: a whole number (LeRobot's fps is an int), at most the replay clock's rate
  VideoCodecChoice video_codec = VideoCodecChoice::kAuto;  // LeRobot: replay/dataset/video_writer.h
  EmbodimentChoice embodiment = EmbodimentChoice::kRobot;
  // Cameras (the robot config's names; empty: every camera), skeleton
  // overlay, renderer options. `human` is set by the export itself.
  FrameRenderOptions frame;
  std::string robot_type;  // info.json robot_type; empty: the model's name
  // Set (LeRobot v3.0 only): this export is shard `of` of a larger one,
  // whose log number `first_log` is this one's log 0. Its episodes stay
  // staged, meta/egotwin_shard.json marking them whole, for `egotwin merge`
  // to join with the other shards' into the files a single export would
  // have written (docs/scale-out.md).
  struct Shard {
    ExportShard of;
    std::size_t first_log = 0;
  };
  std::optional<Shard> shard;
};

// The replay frames a dataset at `fps` takes from a replay of `frames`
// frames at `rate` Hz: output frame k (at k / fps s) is the replay frame
// nearest to it, round(k * rate / fps), for every k whose time lies within
// the replay. Throws std::invalid_argument for fps <= 0 or fps > rate (a
// dataset frame would repeat a replay frame).
std::vector<std::size_t> datasetFrames(std::size_t frames, double rate, double fps);

// One log, ready to replay into episodes.
struct ExportSource {
  std::string name;                        // the log's file name, recorded per episode
  Replay* replay = nullptr;                // runs `model`
  const Timeline* timeline = nullptr;
  const twin::TaskScene* scene = nullptr;  // may be null
  std::string task;                        // the episodes' task; empty: the log's own, else its name
};

// A dataset folder being written. Opening one that holds a dataset from the
// same export (same format, fps, features and logs so far) resumes it:
// whole episodes are kept, files of unfinished ones are removed and the
// episodes written again. A folder holding something else is refused.
class DatasetExport {
 public:
  // Throws std::runtime_error naming the folder when its meta/ (LeRobot) or
  // episode files (ALOHA) do not match these options and this model.
  DatasetExport(std::string out_dir, std::shared_ptr<const twin::RobotModel> model,
                const render::EglContext& context, DatasetExportOptions options);
  ~DatasetExport();
  DatasetExport(const DatasetExport&) = delete;
  DatasetExport& operator=(const DatasetExport&) = delete;

  // Episodes per log (1 or 2) and whether log number `log` (0-based, in the
  // export's order) is whole on disk already.
  int episodesPerLog() const;
  bool logDone(std::size_t log) const;

  // Replays the source and writes log number `log`'s episodes, unless they
  // are whole already; logs must come in order (0, 1, ...). `progress(done,
  // total)` after each dataset frame. Returns the episodes written (0 when
  // skipped).
  int addLog(std::size_t log, const ExportSource& source,
             const std::function<void(std::size_t, std::size_t)>& progress = {});

  // After the last log: LeRobot v3.0 joins the staged episodes into its
  // files and writes meta/, a shard marks its staged episodes whole (the
  // other formats are whole after each log).
  void finish();

  // Dataset frames a source gives per episode, at the export's fps.
  std::size_t framesOf(const ExportSource& source) const;

  // Totals: episodes, frames, seconds spent writing in this process, bytes on disk.
  nlohmann::json summary() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

}  // namespace egotwin::replay
