#include "replay/server/jobs.h"

#include <algorithm>
#include <cctype>
#include <chrono>
#include <ctime>
#include <fstream>
#include <iostream>
#include <functional>
#include <random>
#include <set>
#include <sstream>

#include "replay/commands/commands.h"
#include "twin/atomic_file.h"

namespace egotwin::replay {

namespace fs = std::filesystem;

namespace {

// A string field of a job file; null and absent read as "".
std::string text(const nlohmann::json& j, const char* key) {
  const auto it = j.find(key);
  return it != j.end() && it->is_string() ? it->get<std::string>() : "";
}

bool isFinished(const std::string& state) { return state == "done" || state == "failed" || state == "cancelled"; }

std::string nowUtc() {
  const std::time_t t = std::time(nullptr);
  std::tm tm{};
  gmtime_r(&t, &tm);
  char buf[32];
  std::strftime(buf, sizeof buf, "%Y-%m-%dT%H:%M:%SZ", &tm);
  return buf;
}

std::string newId() {
  static std::mt19937_64 rng(std::random_device{}());
  static std::mutex m;
  std::lock_guard<std::mutex> lock(m);
  char buf[24];
  std::snprintf(buf, sizeof buf, "%016llx", static_cast<unsigned long long>(rng()));
  return buf;
}

// A robot or mapping given by name only: a job never names a file outside
// the data root through them.
std::string presetName(const nlohmann::json& v, const std::string& field) {
  if (!v.is_string()) throw RequestError(400, field + ": expected a string");
  const std::string s = v.get<std::string>();
  if (s.empty() || s.size() > 64) throw RequestError(400, field + ": expected a preset name");
  for (char c : s)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '-' || c == ','))
      throw RequestError(400, field + ": '" + s + "' is not a preset name (letters, digits, _ and - only)");
  return s;
}

// The options object of a request, read field by field; unknown fields
// are refused once every known one has been read.
class OptionReader {
 public:
  explicit OptionReader(const nlohmann::json& o) : o_(o) {
    if (!o_.is_null() && !o_.is_object()) throw RequestError(400, "options: expected an object");
  }
  template <typename T>
  void read(const char* name, T& value) {
    used_.insert(name);
    if (o_.is_null() || !o_.contains(name)) return;
    try {
      value = o_.at(name).get<T>();
    } catch (const nlohmann::json::exception&) {
      throw RequestError(400, std::string("options.") + name + ": wrong type");
    }
  }
  // A choice by its name (options.h), refused naming the allowed ones.
  template <typename E>
  void choice(const char* name, E& value) {
    used_.insert(name);
    if (o_.is_null() || !o_.contains(name)) return;
    const auto& v = o_.at(name);
    if (!v.is_string()) throw RequestError(400, std::string("options.") + name + ": expected one of " + choiceList<E>());
    try {
      value = parseChoice<E>(name, v.get<std::string>());
    } catch (const OptionError& e) {
      throw RequestError(400, "options." + e.option() + ": " + e.reason());
    }
  }
  void preset(const char* name, std::string& value) {
    used_.insert(name);
    if (!o_.is_null() && o_.contains(name)) value = presetName(o_[name], std::string("options.") + name);
  }
  void finish() const {
    if (o_.is_null()) return;
    for (const auto& [key, _] : o_.items())
      if (!used_.count(key)) {
        std::string known;
        for (const auto& k : used_) known += (known.empty() ? "" : ", ") + k;
        throw RequestError(400, "options." + key + ": unknown option; known: " + known);
      }
  }

 private:
  const nlohmann::json& o_;
  std::set<std::string> used_;
};

// A checked request: the log as a path inside the data root.
struct JobSpec {
  std::vector<std::string> logs;  // absolute
  std::string robot;
  nlohmann::json options;
  const RayBackend* ray = nullptr;  // set: an export runs on this cluster
};

using JobCommand = std::function<nlohmann::json(const std::string& out, const CommandHooks&)>;

void readReplayOptions(OptionReader& r, ReplayCommand& c) {
  r.preset("mapping", c.mapping);
  r.read("rate", c.rate);
  r.read("no_physics", c.no_physics);
  r.read("repair", c.repair);
}

// The command's own range checks (replay/commands), as the command line runs them.
template <typename Command>
void check(const Command& c) {
  try {
    checkOptions(c);
  } catch (const OptionError& e) {
    throw RequestError(400, "options." + e.option() + ": " + e.reason());
  }
}

JobCommand replayJob(const JobSpec& s) {
  ReplayCommand c;
  c.log.log = s.logs.at(0);
  c.robot.robot = s.robot;
  OptionReader r(s.options);
  readReplayOptions(r, c);
  r.choice("hands", c.hands);
  r.read("no_self_contact", c.no_self_contact);
  r.read("solver_iterations", c.solver_iterations);
  r.read("no_limit_rows", c.no_limit_rows);
  r.finish();
  check(c);
  return [c](const std::string& out, const CommandHooks& h) mutable {
    c.out = out;
    return runReplayCommand(c, h);
  };
}

JobCommand auditJob(const JobSpec& s) {
  AuditCommand c;
  c.log.log = s.logs.at(0);
  c.robot.robot = s.robot;
  OptionReader r(s.options);
  r.preset("mappings", c.mappings);
  r.choice("hands", c.hands);
  r.read("rate", c.rate);
  r.read("repair", c.repair);
  r.finish();
  check(c);
  return [c](const std::string& out, const CommandHooks& h) mutable {
    c.out = out;
    return runAuditCommand(c, h);
  };
}

JobCommand renderJob(const JobSpec& s) {
#if !EGOTWIN_HAVE_EGL
  (void)s;
  throw RequestError(400, "kind render: this egotwin was built without EGL");
#else
  RenderCommand c;
  c.replay.log.log = s.logs.at(0);
  c.replay.robot.robot = s.robot;
  OptionReader r(s.options);
  readReplayOptions(r, c.replay);
  r.preset("scene", c.scene);
  r.read("cameras", c.cameras);
  r.choice("overlay", c.overlay);
  r.read("every", c.every);
  r.read("human", c.human);
  r.read("no_video", c.no_video);
  r.choice("video_codec", c.video_codec);
  r.read("no_images", c.no_images);
  r.read("lod", c.lod);
  r.read("duration", c.duration);
  r.finish();
  check(c);
  return [c](const std::string& out, const CommandHooks& h) mutable {
    c.replay.out = out;
    return runRenderCommand(c, h);
  };
#endif
}

JobCommand exportJob(const JobSpec& s) {
#if !EGOTWIN_HAVE_EGL
  (void)s;
  throw RequestError(400, "kind export: this egotwin was built without EGL");
#else
  ExportCommand c;
  c.logs = s.logs;
  c.replay.robot.robot = s.robot;
  OptionReader r(s.options);
  readReplayOptions(r, c.replay);
  r.choice("format", c.format);
  r.read("fps", c.fps);
  r.read("cameras", c.cameras);
  r.choice("embodiment", c.embodiment);
  r.preset("scene", c.scene);
  r.choice("overlay", c.overlay);
  r.choice("video_codec", c.video_codec);
  r.read("lod", c.lod);
  r.read("duration", c.duration);
  r.finish();
  check(c);
  if (s.ray) {
    if (c.format != DatasetFormat::kLeRobot)
      throw RequestError(400, "options.format: the server's Ray backend writes LeRobot v3.0 (lerobot) only");
    return [c, ray = *s.ray](const std::string& out, const CommandHooks& h) { return runExportOnRay(c, out, h, ray); };
  }
  return [c](const std::string& out, const CommandHooks& h) mutable {
    c.out = out;
    return runExportCommand(c, h);
  };
#endif
}

struct JobKind {
  const char* name;
  JobCommand (*build)(const JobSpec&);
};

const JobKind kKinds[] = {
    {"replay", replayJob},
    {"audit", auditJob},
    {"render", renderJob},
    {"export", exportJob},
};

const JobKind& kindOf(const std::string& name) {
  for (const auto& k : kKinds)
    if (name == k.name) return k;
  throw RequestError(400, "kind: '" + name + "' is not one of replay, audit, render, export");
}

JobSpec specOf(const nlohmann::json& request, const fs::path& data_root, const JobRunnerOptions& runner) {
  JobSpec s;
  if (runner.ray) s.ray = &*runner.ray;
  auto addLog = [&](const nlohmann::json& v, const std::string& field) {
    if (!v.is_string()) throw RequestError(400, field + ": expected a path relative to the data root");
    try {
      s.logs.push_back(pathInside(data_root, v.get<std::string>()).string());
    } catch (const RequestError& e) {
      throw RequestError(e.status == 404 ? 400 : e.status, field + ": " + e.what());
    }
  };
  if (request.contains("logs")) {
    if (!request["logs"].is_array() || request["logs"].empty())
      throw RequestError(400, "logs: expected a non-empty array of paths");
    for (std::size_t i = 0; i < request["logs"].size(); ++i)
      addLog(request["logs"][i], "logs[" + std::to_string(i) + "]");
  } else if (request.contains("log")) {
    addLog(request["log"], "log");
  } else {
    throw RequestError(400, "log: required (a path relative to the data root)");
  }
  if (request.contains("robot") && !request["robot"].is_null()) s.robot = presetName(request["robot"], "robot");
  if (request.contains("options")) s.options = request["options"];
  return s;
}

// Every regular file under dir, relative, sorted.
std::vector<std::string> filesUnder(const fs::path& dir) {
  std::vector<std::string> out;
  std::error_code ec;
  if (!fs::is_directory(dir, ec)) return out;
  for (auto it = fs::recursive_directory_iterator(dir, ec); !ec && it != fs::recursive_directory_iterator();
       it.increment(ec))
    if (it->is_regular_file()) out.push_back(fs::relative(it->path(), dir).generic_string());
  std::sort(out.begin(), out.end());
  return out;
}

}  // namespace

fs::path pathInside(const fs::path& root, const std::string& relative) {
  if (relative.empty()) throw RequestError(400, "empty path");
  if (relative.find('\0') != std::string::npos) throw RequestError(400, "a path with a NUL byte");
  const fs::path rel(relative);
  if (rel.is_absolute() || relative[0] == '/' || relative[0] == '\\')
    throw RequestError(400, "'" + relative + "': an absolute path; name files relative to the data root");
  for (const auto& part : rel)
    if (part == "..") throw RequestError(400, "'" + relative + "': '..' is not allowed");
  std::error_code ec;
  const fs::path base = fs::weakly_canonical(root, ec);
  const fs::path full = fs::weakly_canonical(root / rel, ec);
  if (ec) throw RequestError(400, "'" + relative + "': " + ec.message());
  // Symlinks resolved: the file must still lie under the root.
  const auto [b, f] = std::mismatch(base.begin(), base.end(), full.begin(), full.end());
  if (b != base.end()) throw RequestError(403, "'" + relative + "' leaves the data root");
  if (!fs::exists(full)) throw RequestError(404, "'" + relative + "': no such file");
  return full;
}

JobRunner::JobRunner(JobRunnerOptions options) : options_(std::move(options)) {
  if (options_.state_dir.empty()) throw std::invalid_argument("--state-dir: required");
  data_root_ = fs::weakly_canonical(options_.data_root.empty() ? fs::current_path() : fs::path(options_.data_root));
  if (std::error_code ec; !fs::is_directory(data_root_, ec))
    throw std::invalid_argument("--data-root " + data_root_.string() + ": no such folder");
  fs::create_directories(fs::path(options_.state_dir) / "jobs");
  // Jobs from an earlier run: finished ones listed, unfinished ones queued again.
  std::vector<std::pair<std::string, std::string>> restored;  // (created, id)
  for (const auto& entry : fs::directory_iterator(fs::path(options_.state_dir) / "jobs")) {
    if (entry.path().extension() != ".json" || !entry.is_regular_file()) continue;
    nlohmann::json j;
    try {
      std::ifstream in(entry.path());
      j = nlohmann::json::parse(in);
    } catch (const std::exception&) {
      continue;  // a file this server did not write whole
    }
    auto job = std::make_shared<Job>();
    job->id = text(j, "id");
    if (job->id.empty() || job->id != entry.path().stem().string()) continue;
    job->kind = text(j, "kind");
    job->state = text(j, "state");
    job->error = text(j, "error");
    job->request = j.value("request", nlohmann::json::object());
    job->created = text(j, "created");
    job->finished = text(j, "finished");
    if (j.contains("artifacts") && j["artifacts"].is_array())
      for (const auto& a : j["artifacts"])
        if (a.is_string()) job->artifacts.push_back(a.get<std::string>());
    job->summary = j.value("summary", nlohmann::json());
    if (isFinished(job->state)) {
      job->progress = job->state == "done" ? 1 : 0;
    } else {
      job->state = "queued";
      job->progress = 0;
      std::error_code ec;
      fs::remove_all(jobDir(job->id), ec);
      restored.emplace_back(job->created, job->id);
      std::lock_guard<std::mutex> lock(mutex_);
      persist(*job);
    }
    jobs_[job->id] = job;
  }
  std::sort(restored.begin(), restored.end());
  for (const auto& [_, id] : restored) queue_.push_back(id);
  restore_.requeued = static_cast<int>(restored.size());
  restore_.finished = static_cast<int>(jobs_.size() - restored.size());
  // Temporaries of writes a killed server never finished (twin/atomic_file.h
  // names them NAME.part-PID-N): in the state folder and under uploads/.
  for (const fs::path& top : {fs::path(options_.state_dir) / "jobs", data_root_ / "uploads"}) {
    std::error_code ec;
    if (!fs::is_directory(top, ec)) continue;
    std::vector<fs::path> partial;
    for (auto it = fs::recursive_directory_iterator(top, ec); !ec && it != fs::recursive_directory_iterator();
         it.increment(ec))
      if (it->path().filename().string().find(".part-") != std::string::npos) partial.push_back(it->path());
    for (const auto& p : partial) restore_.partial_removed += fs::remove_all(p, ec) > 0;
  }
  for (int i = 0; i < options_.workers; ++i) threads_.emplace_back([this] { work(); });
}

JobRunner::~JobRunner() { drain(); }

std::vector<std::string> JobRunner::kinds() {
  std::vector<std::string> out;
  for (const auto& k : kKinds) out.push_back(k.name);
  return out;
}

fs::path JobRunner::jobDir(const std::string& id) const { return fs::path(options_.state_dir) / "jobs" / id; }

nlohmann::json JobRunner::view(const Job& job) const {
  return {{"id", job.id},           {"kind", job.kind},         {"state", job.state},
          {"progress", job.progress}, {"error", job.error.empty() ? nlohmann::json() : nlohmann::json(job.error)},
          {"artifacts", job.artifacts}, {"created", job.created}, {"finished", job.finished.empty() ? nlohmann::json() : nlohmann::json(job.finished)},
          {"summary", job.summary}};
}

void JobRunner::persist(const Job& job) const {
  nlohmann::json j = view(job);
  j["request"] = job.request;
  twin::writeFileAtomically((fs::path(options_.state_dir) / "jobs" / (job.id + ".json")).string(), j.dump(2, ' ', false, nlohmann::json::error_handler_t::replace) + "\n");
}

bool JobRunner::tryPersist(const Job& job) const {
  try {
    persist(job);
    return true;
  } catch (const std::exception& e) {
    std::cerr << "egotwin serve: job " << job.id << " is " << job.state
              << " but its state file cannot be written (" << e.what()
              << "); after a restart it will be taken from its last written state\n";
    return false;
  }
}

nlohmann::json JobRunner::submit(const nlohmann::json& request) {
  if (!request.is_object()) throw RequestError(400, "expected a JSON object {\"kind\", \"log\", \"robot\", \"options\"}");
  for (const auto& [key, _] : request.items())
    if (key != "kind" && key != "log" && key != "logs" && key != "robot" && key != "options")
      throw RequestError(400, key + ": unknown field; known: kind, log, logs, robot, options");
  if (!request.contains("kind") || !request["kind"].is_string()) throw RequestError(400, "kind: required (a string)");
  const JobKind& kind = kindOf(request["kind"].get<std::string>());
  kind.build(specOf(request, data_root_, options_));  // checks everything before queueing
  auto job = std::make_shared<Job>();
  job->id = newId();
  job->kind = kind.name;
  job->state = "queued";
  job->request = request;
  job->created = nowUtc();
  std::lock_guard<std::mutex> lock(mutex_);
  if (stopping_) throw RequestError(503, "the server is shutting down");
  try {
    persist(*job);  // first: a job the state folder cannot hold is not taken
  } catch (const std::exception& e) {
    throw RequestError(507, "the state folder " + options_.state_dir + " cannot take the job: " + e.what());
  }
  jobs_[job->id] = job;
  queue_.push_back(job->id);
  wake_.notify_one();
  return view(*job);
}

nlohmann::json JobRunner::list() const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<const Job*> sorted;
  for (const auto& [_, j] : jobs_) sorted.push_back(j.get());
  std::sort(sorted.begin(), sorted.end(),
            [](const Job* a, const Job* b) { return std::tie(a->created, a->id) < std::tie(b->created, b->id); });
  nlohmann::json out = nlohmann::json::array();
  for (const Job* j : sorted) out.push_back(view(*j));
  return out;
}

nlohmann::json JobRunner::get(const std::string& id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) throw RequestError(404, "no job '" + id + "'");
  return view(*it->second);
}

nlohmann::json JobRunner::cancel(const std::string& id) {
  std::lock_guard<std::mutex> lock(mutex_);
  const auto it = jobs_.find(id);
  if (it == jobs_.end()) throw RequestError(404, "no job '" + id + "'");
  Job& job = *it->second;
  if (isFinished(job.state)) throw RequestError(409, "job '" + id + "' is already " + job.state);
  job.cancel = true;
  if (job.state == "queued") {
    queue_.erase(std::remove(queue_.begin(), queue_.end(), id), queue_.end());
    job.state = "cancelled";
    job.finished = nowUtc();
    persist(job);
    ++finished_total_;
  }
  return view(job);
}

fs::path JobRunner::artifact(const std::string& id, const std::string& path) const {
  // The path's form first: a traversal attempt is refused whatever the job's state.
  try {
    pathInside(jobDir(id) / "out", path);
  } catch (const RequestError& e) {
    if (e.status != 404) throw;
  }
  {
    std::lock_guard<std::mutex> lock(mutex_);
    const auto it = jobs_.find(id);
    if (it == jobs_.end()) throw RequestError(404, "no job '" + id + "'");
    if (it->second->state != "done") throw RequestError(409, "job '" + id + "' is " + it->second->state);
  }
  const fs::path file = pathInside(jobDir(id) / "out", path);
  if (!fs::is_regular_file(file)) throw RequestError(404, "'" + path + "' is not a file");
  return file;
}

std::map<std::string, std::size_t> JobRunner::countByState() const {
  std::map<std::string, std::size_t> out{{"queued", 0}, {"running", 0}, {"done", 0}, {"failed", 0}, {"cancelled", 0}};
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [_, j] : jobs_) ++out[j->state];
  return out;
}

void JobRunner::drain() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  for (auto& t : threads_)
    if (t.joinable()) t.join();
  threads_.clear();
}

void JobRunner::work() {
  for (;;) {
    std::shared_ptr<Job> job;
    {
      std::unique_lock<std::mutex> lock(mutex_);
      wake_.wait(lock, [&] { return stopping_ || !queue_.empty(); });
      if (stopping_) return;
      job = jobs_.at(queue_.front());
      queue_.erase(queue_.begin());
      job->state = "running";
      // A state folder that takes no file (full, gone) must not end the
      // worker: the job runs, and runs again after a restart.
      tryPersist(*job);
    }
    runJob(job);
  }
}

void JobRunner::runJob(const std::shared_ptr<Job>& job) {
  const fs::path dir = jobDir(job->id);
  std::error_code ec;
  fs::remove_all(dir, ec);
  std::ostringstream text;
  CommandHooks hooks;
  hooks.out = &text;
  hooks.warnings = &text;
  hooks.progress = [&](const std::string&, std::size_t done, std::size_t total) {
    std::lock_guard<std::mutex> lock(mutex_);
    job->progress = total ? std::min(1.0, static_cast<double>(done) / total) : 0;
  };
  hooks.cancelled = [&] { return job->cancel.load(); };
  // The live view: the job's robot as a Foxglove source while it runs,
  // a frame every 1/30 s of wall-clock time at most (a job replays far faster
  // than real time).
  int live = 0;
  auto last_shown = std::chrono::steady_clock::time_point{};
  if (options_.foxglove)
    hooks.frame = [&](const std::shared_ptr<const twin::RobotModel>& model, const ReplayFrame& f,
                      const std::vector<twin::LinkPairDistance>* contacts) {
      const auto now = std::chrono::steady_clock::now();
      if (live && now - last_shown < std::chrono::milliseconds(33)) return;
      last_shown = now;
      if (!live) live = options_.foxglove->addSource(model, "/jobs/" + job->id);
      options_.foxglove->publish(live, f.q_achieved, contacts ? *contacts : std::vector<twin::LinkPairDistance>{});
    };
  std::string state = "done", error;
  nlohmann::json summary;
  try {
    fs::create_directories(dir / "out");
    const JobCommand command = kindOf(job->kind).build(specOf(job->request, data_root_, options_));
    summary = command((dir / "out").string(), hooks);
  } catch (const CommandCancelled&) {
    state = "cancelled";
  } catch (const std::exception& e) {
    state = "failed";
    error = e.what();
  }
  if (live) options_.foxglove->removeStream(live);
  // A job that did not finish leaves no partial files (a full disk gets its
  // space back): only its log.
  if (state != "done") {
    fs::remove_all(dir / "out", ec);
    fs::create_directories(dir / "out", ec);
  }
  try {
    twin::writeFileAtomically((dir / "out" / "log.txt").string(), text.str());
  } catch (const std::exception& e) {
    if (state == "done") state = "failed";
    error += std::string(error.empty() ? "" : "; ") + "its log: " + e.what();
    if (state == "failed") fs::remove_all(dir / "out", ec);
  }
  std::lock_guard<std::mutex> lock(mutex_);
  job->state = state;
  job->error = error;
  job->finished = nowUtc();
  if (state == "done") {
    job->progress = 1;
    job->summary = summary;
    for (const auto& f : filesUnder(dir / "out")) job->artifacts.push_back(f);
  }
  tryPersist(*job);
  ++finished_total_;
}

}  // namespace egotwin::replay
