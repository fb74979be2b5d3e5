#include "replay/dataset/dataset_export.h"

#include <fcntl.h>
#include <sys/file.h>
#include <unistd.h>

#include <cerrno>
#include <algorithm>
#include <chrono>
#include <cstring>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <stdexcept>

#include "replay/dataset/aloha_writer.h"
#include "replay/dataset/episode_features.h"
#include "replay/dataset/lerobot_v30_writer.h"
#include "replay/dataset/lerobot_writer.h"
#include "replay/dataset/video_writer.h"
#include "twin/atomic_file.h"

namespace egotwin::replay {

namespace fs = std::filesystem;
using nlohmann::json;

std::vector<std::size_t> datasetFrames(std::size_t frames, double rate, double fps) {
  if (!(fps > 0) || !(rate > 0)) throw std::invalid_argument("dataset export: fps and rate must be positive");
  if (fps > rate + 1e-9)
    throw std::invalid_argument("dataset export: --fps " + std::to_string(fps) + " is above the replay clock's " +
                                std::to_string(rate) + " Hz");
  std::vector<std::size_t> out;
  if (frames == 0) return out;
  const double last_t = static_cast<double>(frames - 1) / rate;  // s, the replay's last frame
  for (std::size_t k = 0; static_cast<double>(k) / fps <= last_t + 1e-9; ++k)
    out.push_back(std::min(frames - 1, static_cast<std::size_t>(std::llround(static_cast<double>(k) * rate / fps))));
  return out;
}

namespace {

// Temporaries: twin::AtomicFile's ("<name>.part-<pid>-<n>", every writer here)
// and those of earlier versions (".<name>.partial.<ext>").
bool isTemporary(const fs::path& p) {
  const std::string n = p.filename().string();
  return n.find(".partial") != std::string::npos || n.find(".part-") != std::string::npos;
}

void removeTemporaries(const fs::path& dir) {
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return;
  std::vector<fs::path> stale;
  for (const auto& e : fs::recursive_directory_iterator(dir, ec))
    if (e.is_regular_file() && isTemporary(e.path())) stale.push_back(e.path());
  for (const auto& p : stale) fs::remove(p, ec);
}

}  // namespace

// An exclusive hold on a dataset folder while an export writes it (flock:
// released by the kernel when the process ends, however it ends), so that a
// retried shard never shares its folder with a writer still running.
class FolderLock {
 public:
  explicit FolderLock(const fs::path& dir) : path_(dir / ".egotwin-export.lock") {
    fd_ = ::open(path_.c_str(), O_RDWR | O_CREAT | O_CLOEXEC, 0644);
    if (fd_ < 0) throw std::runtime_error(path_.string() + ": cannot create the export's lock: " + std::strerror(errno));
    if (::flock(fd_, LOCK_EX | LOCK_NB) != 0) {
      ::close(fd_);
      throw std::runtime_error(dir.string() + ": another egotwin export is writing this folder (" + path_.string() +
                               " is held); wait for it or stop it");
    }
  }
  ~FolderLock() {
    ::unlink(path_.c_str());
    ::close(fd_);
  }
  FolderLock(const FolderLock&) = delete;
  FolderLock& operator=(const FolderLock&) = delete;

 private:
  fs::path path_;
  int fd_ = -1;
};

struct DatasetExport::Impl {
  fs::path out;
  std::unique_ptr<FolderLock> lock;
  std::shared_ptr<const twin::RobotModel> model;
  const render::EglContext* context = nullptr;
  DatasetExportOptions options;
  VideoCodec codec;
  std::vector<std::string> cameras;        // robot camera names, in order
  std::vector<std::pair<int, int>> sizes;  // (width, height) per camera
  std::unique_ptr<EpisodeFeatures> columns;
  LeRobotMeta meta;                     // v2.1
  std::unique_ptr<LeRobotV30Writer> v30;  // v3.0

  // Whole episodes (LeRobot: in meta/; ALOHA: files), in index order.
  std::vector<json> episodes;       // episodes.jsonl objects
  std::vector<std::string> tasks;   // tasks.jsonl, in order of first use
  std::size_t frames_total = 0;
  double seconds = 0;               // s, writing in this process
  std::size_t written = 0;          // episodes written by this process

  bool lerobot() const { return options.format != DatasetFormat::kAloha; }
  bool v21() const { return options.format == DatasetFormat::kLeRobotV21; }
  int perLog() const { return options.embodiment == EmbodimentChoice::kBoth ? 2 : 1; }
  bool humanEpisode(int slot) const {
    return options.embodiment == EmbodimentChoice::kHuman || (options.embodiment == EmbodimentChoice::kBoth && slot == 1);
  }
  fs::path alohaPath(std::size_t e) const { return out / ("episode_" + std::to_string(e) + ".hdf5"); }

  json exportIdentity() const {
    json id = {{"format", options.format == DatasetFormat::kLeRobot ? "lerobot-v3.0" : v21() ? "lerobot-v2.1" : "aloha"},
            {"fps", options.fps},
            {"robot", model->name},
            {"cameras", cameras},
            {"embodiment", options.embodiment == EmbodimentChoice::kBoth    ? "both"
                           : options.embodiment == EmbodimentChoice::kHuman ? "human"
                                                                            : "robot"},
            {"skeleton", options.frame.skeleton},
            {"features", columns->features()}};
    if (options.shard)
      id["shard"] = {{"index", options.shard->of.index},
                     {"count", options.shard->of.count},
                     {"first_episode", options.shard->first_log * std::size_t(perLog())}};
    return id;
  }

  json fpsJson() const {
    const double r = std::round(options.fps);
    return std::abs(r - options.fps) < 1e-12 ? json(static_cast<std::int64_t>(r)) : json(options.fps);
  }

  std::size_t taskIndex(const std::string& task) {
    for (std::size_t i = 0; i < tasks.size(); ++i)
      if (tasks[i] == task) return i;
    tasks.push_back(task);
    return tasks.size() - 1;
  }

  void writeMeta() const {
    const LeRobotInfo info{options.robot_type.empty() ? model->name : options.robot_type, fpsJson(), cameras.size(),
                           columns->features()};
    meta.write(out, info, tasks, frames_total);
  }

  void loadLeRobot() {
    auto kept = [&](json ep) {
      for (const auto& t : ep.at("tasks")) taskIndex(t.get<std::string>());
      frames_total += ep.at("length").get<std::size_t>();
      episodes.push_back(std::move(ep));
    };
    if (v30)
      v30->load(kept);
    else
      meta.load(out, cameras, kept);
  }

  void loadAloha() {
    for (std::size_t e = 0; alohaEpisodeWhole(alohaPath(e).string()); ++e) episodes.push_back(json{{"episode_index", e}});
  }

  // ---- one log ----

  // One episode being written.
  struct Episode {
    std::size_t index = 0;
    bool human = false;
    std::size_t first_index = 0;  // the global `index` of its frame 0
    std::size_t task = 0;
    std::unique_ptr<LeRobotEpisode> lerobot;
    std::unique_ptr<AlohaEpisode> aloha;
  };

  // Throws unless `source` replays this export's robot, comes in order and
  // matches the whole episodes already written for log number `log`.
  void checkSource(std::size_t log, const ExportSource& source) const {
    if (!source.replay || !source.timeline) throw std::invalid_argument("dataset export: a source without a replay");
    // The same robot (each log's replay may hold its own copy of the model).
    if (source.replay->model().name != model->name || source.replay->model().nq != model->nq)
      throw std::invalid_argument("dataset export: the replay runs " + source.replay->model().name + ", not " +
                                  model->name);
    const std::size_t first = log * perLog();
    if (first > episodes.size())
      throw std::logic_error("dataset export: log " + std::to_string(log) + " before the logs ahead of it");
    // Whole episodes of this log must come from the same log and embodiment.
    for (int slot = 0; slot < perLog() && first + slot < episodes.size(); ++slot) {
      const json& ep = episodes[first + slot];
      if (lerobot() && (ep.value("source_log", "") != source.name ||
                        ep.value("embodiment", "") != (humanEpisode(slot) ? "human" : "robot")))
        throw std::runtime_error(out.string() + ": episode " + std::to_string(first + slot) + " was written from " +
                                 ep.value("source_log", "?") + " (" + ep.value("embodiment", "?") +
                                 "), not from " + source.name + "; export into a new folder");
    }
  }

  // The log's episodes not on disk yet, their files open for T frames.
  std::vector<Episode> openEpisodes(std::size_t first, std::size_t T, const std::string& task) {
    std::vector<Episode> todo;
    std::size_t next_index = frames_total;
    for (int slot = 0; slot < perLog(); ++slot) {
      if (first + slot < episodes.size()) continue;
      Episode ep;
      ep.index = first + slot;
      ep.human = humanEpisode(slot);
      ep.first_index = next_index;
      next_index += T;
      ep.task = taskIndex(task);
      if (v30) {
        if (v30->finished())
          throw std::runtime_error(out.string() + " holds a finished dataset of " + std::to_string(episodes.size()) +
                                   " episodes; export the other logs into a new folder and join them with "
                                   "`egotwin merge`");
        ep.lerobot = v30->beginEpisode(ep.index, T, ep.first_index, ep.task);
      } else if (lerobot()) {
        ep.lerobot = std::make_unique<LeRobotEpisode>(leRobotV21Files(out, ep.index, cameras), ep.index, T,
                                                      ep.first_index, ep.task, columns->schema(), cameras, sizes,
                                                      codec, options.fps);
      } else {
        std::vector<AlohaCamera> cams;
        for (std::size_t c = 0; c < cameras.size(); ++c) cams.push_back({cameras[c], sizes[c].first, sizes[c].second});
        ep.aloha = std::make_unique<AlohaEpisode>(alohaPath(ep.index).string(), T, 2 * columns->handDim(),
                                                  columns->armDim(), cams);
      }
      todo.push_back(std::move(ep));
    }
    return todo;
  }

  // Replays the source and writes the dataset frames `picks` of every
  // episode in `todo`.
  void writeFrames(const ExportSource& source, const std::vector<std::size_t>& picks, std::vector<Episode>& todo,
                   const std::function<void(std::size_t, std::size_t)>& progress) {
    const Timeline& timeline = *source.timeline;
    const std::size_t T = picks.size();
    bool any_human = false;
    for (const auto& ep : todo) any_human = any_human || ep.human;

    FrameRenderOptions fo = options.frame;
    fo.cameras = cameras;
    fo.human = any_human;
    if (fo.human && !fo.human_video) fo.human_video = humanVideoOf(source.timeline->log());
    fo.passes.depth = fo.passes.segmentation = false;
    FrameRenderer renderer(model, *context, source.scene, fo);
    // Black frames for a human episode's wrist cameras; the ego camera's human view.
    std::vector<render::Image> black(cameras.size());
    for (std::size_t c = 0; c < cameras.size(); ++c) {
      black[c].width = sizes[c].first;
      black[c].height = sizes[c].second;
      black[c].data.assign(std::size_t(sizes[c].first) * sizes[c].second * 3, 0);
    }

    RenderedViews views;
    TimelineFrame input;
    std::size_t k = 0;
    source.replay->run(timeline, [&](const ReplayFrame& f) {
      while (k < T && picks[k] == f.index) {
        timeline.frame(f.index, input);
        renderer.render(f, input, views);
        const std::string subtask(input.subtask);
        for (Episode& ep : todo) {
          const EpisodeRow r = columns->rowOf(f, ep.human);
          const float wrist_valid = ep.human ? 0.0f : 1.0f;
          std::vector<const render::Image*> images(cameras.size());
          for (std::size_t c = 0; c < cameras.size(); ++c) {
            if (!ep.human)
              images[c] = &views.robot[c].color;
            else
              images[c] = cameras[c] == "ego" || cameras[c].find("wrist") == std::string::npos ? &views.human[c]
                                                                                                 : &black[c];
          }
          if (ep.lerobot)
            ep.lerobot->append(k, r, wrist_valid, subtask, images);
          else
            ep.aloha->write(k, r.action, r.state, r.arm, !ep.human, images, subtask);
        }
        ++k;
        if (progress) progress(k, T);
      }
    });
    if (k != T) throw std::runtime_error(source.name + ": the replay gave " + std::to_string(k) + " of " +
                                         std::to_string(T) + " dataset frames");
  }

  // Files first, renamed when whole; then meta/ for each episode in turn.
  void finishEpisodes(std::vector<Episode>& todo, std::size_t T, const std::string& source_name) {
    for (Episode& ep : todo) {
      const std::size_t paired = ep.index % 2 == 0 ? ep.index + 1 : ep.index - 1;
      json record = {{"episode_index", ep.index}, {"tasks", {tasks[ep.task]}}, {"length", T},
                     {"embodiment", ep.human ? "human" : "robot"}, {"source_log", source_name}};
      record["paired_episode_index"] = perLog() == 2 ? json(paired) : json(nullptr);
      if (v30) {
        v30->endEpisode(*ep.lerobot, record, ep.first_index, T);
        episodes.push_back(record);
        frames_total += T;
      } else if (ep.lerobot) {
        const json stats = ep.lerobot->finish();
        meta.addEpisode(record, ep.index, stats);
        episodes.push_back(record);
        frames_total += T;
        writeMeta();
      } else {
        json attributes = {{"embodiment", record["embodiment"]}, {"source_log", source_name},
                           {"task", tasks[ep.task]}, {"fps", options.fps}, {"episode_index", ep.index},
                           {"paired_episode_index", perLog() == 2 ? std::int64_t(paired) : std::int64_t(-1)}};
        ep.aloha->finish(attributes);
        episodes.push_back(record);
        frames_total += T;
      }
      ++written;
    }
  }

  int addLog(std::size_t log, const ExportSource& source, const std::function<void(std::size_t, std::size_t)>& progress) {
    checkSource(log, source);
    const std::size_t first = log * perLog();
    if (first + perLog() <= episodes.size()) return 0;

    const Timeline& timeline = *source.timeline;
    const std::vector<std::size_t> picks = datasetFrames(timeline.frameCount(), timeline.rate(), options.fps);
    const std::size_t T = picks.size();
    if (T == 0) throw std::runtime_error(source.name + ": no frames to export");
    const auto start = std::chrono::steady_clock::now();

    const std::string task = !source.task.empty()             ? source.task
                             : timeline.log().task.empty() ? source.name
                                                           : timeline.log().task;
    std::vector<Episode> todo = openEpisodes(first, T, task);
    writeFrames(source, picks, todo, progress);
    finishEpisodes(todo, T, source.name);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
    return static_cast<int>(todo.size());
  }
};

DatasetExport::DatasetExport(std::string out_dir, std::shared_ptr<const twin::RobotModel> model,
                             const render::EglContext& context, DatasetExportOptions options)
    : impl_(std::make_unique<Impl>()) {
  Impl& I = *impl_;
  I.out = out_dir;
  I.model = std::move(model);
  I.context = &context;
  I.options = std::move(options);
  if (!(I.options.fps > 0)) throw std::invalid_argument("dataset export: --fps must be positive");
  if (I.options.shard && I.options.format != DatasetFormat::kLeRobot)
    throw std::invalid_argument("dataset export: --shard writes LeRobot v3.0 shards for `egotwin merge`; drop --format "
                                "or give --format lerobot");
  // LeRobot types fps as an integer (DatasetInfo.fps: int, lerobot v0.6.1 datasets/utils.py).
  if (I.options.format != DatasetFormat::kAloha && std::abs(I.options.fps - std::round(I.options.fps)) > 1e-9)
    throw std::invalid_argument("dataset export: --fps " + std::to_string(I.options.fps) +
                                " is not a whole number, and LeRobot types fps as an integer");
  const twin::RobotModel& m = *I.model;
  std::string valid;
  for (const auto& c : m.cameras) valid += (valid.empty() ? "" : ", ") + c.name;
  I.cameras = I.options.frame.cameras;
  if (I.cameras.empty())
    for (const auto& c : m.cameras) I.cameras.push_back(c.name);
  for (const auto& name : I.cameras) {
    const twin::CameraDesc* found = nullptr;
    for (const auto& c : m.cameras)
      if (c.name == name) found = &c;
    if (!found) throw std::invalid_argument("no camera '" + name + "' on " + m.name + "; its cameras: " + valid);
    I.sizes.push_back({found->width, found->height});
  }
  fs::create_directories(I.out);
  I.lock = std::make_unique<FolderLock>(I.out);  // before anything of a writer still running is touched
  removeTemporaries(I.out);
  if (I.lerobot()) I.codec = findVideoCodec(I.options.video_codec);
  I.columns = std::make_unique<EpisodeFeatures>(m, I.cameras, I.sizes, I.codec.name, I.fpsJson());

  // The export's identity: a resume must be the same export.
  const fs::path identity_file = I.out / (I.lerobot() ? "meta/egotwin_export.json" : "egotwin_export.json");
  const json identity = I.exportIdentity();
  if (fs::exists(identity_file)) {
    const json was = json::parse(std::ifstream(identity_file, std::ios::binary));
    if (was != identity)
      throw std::runtime_error(out_dir + " holds another export (" + identity_file.filename().string() +
                               " differs in format, fps, robot, cameras, embodiment or features); export into a new "
                               "folder");
  } else if (std::any_of(fs::directory_iterator(I.out), fs::directory_iterator(),
                         [](const fs::directory_entry& e) { return e.path().filename() != ".egotwin-export.lock"; })) {
    throw std::runtime_error(out_dir + " is not empty and holds no egotwin export; export into a new folder");
  }
  twin::writeFileAtomically(identity_file.string(), identity.dump(2) + "\n");
  if (I.options.format == DatasetFormat::kLeRobot) {
    I.v30 = std::make_unique<LeRobotV30Writer>(
        I.out, I.columns->schema(), I.cameras, I.sizes, I.codec, I.options.fps,
        LeRobotInfo{I.options.robot_type.empty() ? m.name : I.options.robot_type, I.fpsJson(), I.cameras.size(),
                    I.columns->features()});
    I.loadLeRobot();
  } else if (I.lerobot()) {
    I.loadLeRobot();
    I.writeMeta();
  } else {
    I.loadAloha();
  }
}

DatasetExport::~DatasetExport() = default;

void DatasetExport::finish() {
  Impl& I = *impl_;
  if (!I.v30) return;
  if (!I.options.shard) {
    I.v30->finish(I.tasks);
    return;
  }
  // A shard: its episodes stay staged; this marks them whole for the merge.
  const json marker = {{"index", I.options.shard->of.index},
                       {"count", I.options.shard->of.count},
                       {"first_episode", I.options.shard->first_log * std::size_t(I.perLog())},
                       {"episodes", I.episodes.size()},
                       {"frames", I.frames_total},
                       {"robot_type", I.options.robot_type.empty() ? I.model->name : I.options.robot_type},
                       {"fps", I.fpsJson()},
                       {"features", I.columns->features()}};
  twin::writeFileAtomically((I.out / "meta" / "egotwin_shard.json").string(), marker.dump(2) + "\n");
}

int DatasetExport::episodesPerLog() const { return impl_->perLog(); }

bool DatasetExport::logDone(std::size_t log) const {
  return (log + 1) * impl_->perLog() <= impl_->episodes.size();
}

int DatasetExport::addLog(std::size_t log, const ExportSource& source,
                          const std::function<void(std::size_t, std::size_t)>& progress) {
  return impl_->addLog(log, source, progress);
}

std::size_t DatasetExport::framesOf(const ExportSource& source) const {
  return datasetFrames(source.timeline->frameCount(), source.timeline->rate(), impl_->options.fps).size();
}

nlohmann::json DatasetExport::summary() const {
  const Impl& I = *impl_;
  std::uintmax_t bytes = 0;
  std::error_code ec;
  for (const auto& e : fs::recursive_directory_iterator(I.out, ec))
    if (e.is_regular_file()) bytes += e.file_size();
  return {{"episodes", I.episodes.size()},
          {"episodes_written", I.written},
          {"frames", I.frames_total},
          {"fps", I.options.fps},
          {"cameras", I.cameras},
          {"seconds", I.seconds},
          {"bytes", bytes},
          {"codec", I.codec.name}};
}

}  // namespace egotwin::replay
