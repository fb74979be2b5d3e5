// Batch jobs for the server: a request checked at submission, queued,
// run by worker threads through the CLI's own command functions
// (replay/commands/commands.h), and kept as one JSON file per job in a state folder.
//
// Ports: in  job requests {"kind", "log" (relative to the data root),
//            "robot", "options"}, cancel requests;
//        out per job STATE/jobs/ID.json (written atomically at every state
//            change) and its artifacts under STATE/jobs/ID/; job views as
//            JSON for the HTTP API.
// Called by the server's routes (replay/server/http_routes.cc).
//
// After a restart the finished jobs are listed again with their artifacts
// and unfinished ones are queued again from the start.
#pragma once

#include <atomic>
#include <condition_variable>
#include <cstddef>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <stdexcept>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include <nlohmann/json.hpp>

#include "replay/server/foxglove_live.h"
#include "replay/server/ray_backend.h"

namespace egotwin::replay {

// A request the server refuses: the HTTP status (400, 403, 404, 409) and why.
struct RequestError : std::runtime_error {
  RequestError(int status, const std::string& why) : std::runtime_error(why), status(status) {}
  int status;
};

// `relative` resolved inside `root`: 400 for an empty, absolute or `..`
// path, 403 for one that leaves root through a symlink, 404 when absent.
std::filesystem::path pathInside(const std::filesystem::path& root, const std::string& relative);

struct JobRunnerOptions {
  std::string state_dir;  // holds jobs/ID.json and jobs/ID/
  std::string data_root;  // job logs are named relative to it
  int workers = 1;        // threads running jobs; 0: jobs stay queued
  // Set: export jobs run on this Ray cluster (ray_backend.h), the others here.
  std::optional<RayBackend> ray;
  // Set: each running replay, audit and render job is shown there, as
  // /jobs/<id>/... at most 30 frames a second (foxglove_live.h).
  FoxgloveLive* foxglove = nullptr;
};

// What a runner found of an earlier run in its state folder.
struct RestoreReport {
  int finished = 0;         // finished jobs, listed as they were
  int requeued = 0;         // queued or running when the earlier server stopped: queued again
  int partial_removed = 0;  // temporaries of writes it never finished, removed
};

class JobRunner {
 public:
  explicit JobRunner(JobRunnerOptions options);
  const RestoreReport& restored() const { return restore_; }
  ~JobRunner();  // drains

  // Checks the request (kind, log path, robot, options) and queues it;
  // returns the new job's view. Throws RequestError.
  nlohmann::json submit(const nlohmann::json& request);
  nlohmann::json list() const;
  nlohmann::json get(const std::string& id) const;  // throws RequestError(404)
  // Cancels a queued or running job (a running one stops at its next
  // frame); throws RequestError 404 for an unknown job, 409 for a finished one.
  nlohmann::json cancel(const std::string& id);
  // An artifact's file; throws RequestError.
  std::filesystem::path artifact(const std::string& id, const std::string& path) const;

  // Jobs per state, for /metrics and /v1/health.
  std::map<std::string, std::size_t> countByState() const;
  std::size_t finishedTotal() const { return finished_total_; }
  // Stops taking queued jobs and waits for the running ones to finish.
  void drain();
  static std::vector<std::string> kinds();

 private:
  struct Job {
    std::string id, kind, state, error;
    nlohmann::json request;
    double progress = 0;
    std::vector<std::string> artifacts;
    nlohmann::json summary;
    std::string created, finished;
    std::atomic<bool> cancel{false};
  };
  nlohmann::json view(const Job& job) const;
  void persist(const Job& job) const;  // under mutex_
  // persist(), saying on stderr when the state file cannot be written; false then.
  bool tryPersist(const Job& job) const;
  void work();
  void runJob(const std::shared_ptr<Job>& job);
  std::filesystem::path jobDir(const std::string& id) const;

  JobRunnerOptions options_;
  std::filesystem::path data_root_;
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  std::map<std::string, std::shared_ptr<Job>> jobs_;
  std::vector<std::string> queue_;  // ids, oldest first
  std::vector<std::thread> threads_;
  bool stopping_ = false;
  std::atomic<std::size_t> finished_total_{0};
  RestoreReport restore_;
};

}  // namespace egotwin::replay
