#include "replay/cli/serve_command.h"

#include <signal.h>
#include <sys/resource.h>

#include <filesystem>
#include <iostream>
#include <memory>
#include <string>

#include "replay/server/server.h"

namespace egotwin::cli {

namespace {

struct ServeArgs {
  std::string listen = "127.0.0.1:8700";
  std::string data_root = ".";
  std::string state_dir = "egotwin-state";
  std::string token_file;
  int workers = 1;
  double watchdog_ms = 250;
  std::size_t max_body = 1 << 20;
  int max_streams = 100;
  double header_timeout_ms = 2000;
  std::string backend = "local";  // where export jobs run: local workers or ray
  std::string ray_address, ray_python;
  int ray_shards = 0;
};

// The Python of the environment this egotwin was installed into (a wheel
// puts both in one bin/), else python3 on PATH.
std::string pythonBesideThisExecutable() {
  std::error_code ec;
  const std::filesystem::path self = std::filesystem::read_symlink("/proc/self/exe", ec);
  if (!ec)
    for (const char* name : {"python3", "python"})
      if (std::filesystem::exists(self.parent_path() / name)) return (self.parent_path() / name).string();
  return "python3";
}

// Serves until SIGTERM or SIGINT, then stops accepting and lets running
// jobs finish (queued ones stay queued in the state folder).
int runServe(const ServeArgs& a) {
  egotwin::replay::ServerOptions o;
  o.listen = a.listen;
  o.data_root = a.data_root;
  o.state_dir = a.state_dir;
  if (!a.token_file.empty()) o.token = egotwin::replay::readTokenFile(a.token_file);
  o.workers = a.workers;
  o.watchdog_s = a.watchdog_ms / 1000;
  o.max_body_bytes = a.max_body;
  o.max_streams = a.max_streams;
  o.header_timeout_s = a.header_timeout_ms / 1000;
  if (a.backend == "ray")
    o.ray = egotwin::replay::RayBackend{a.ray_python.empty() ? pythonBesideThisExecutable() : a.ray_python,
                                        a.ray_address, a.ray_shards};
  // Every connection is a descriptor (two for a stream): the soft limit
  // raised to the hard one, so hundreds of idle clients do not exhaust it.
  rlimit files{};
  if (getrlimit(RLIMIT_NOFILE, &files) == 0 && files.rlim_cur < files.rlim_max) {
    files.rlim_cur = files.rlim_max;
    setrlimit(RLIMIT_NOFILE, &files);
  }
  // Blocked before any thread starts, so only sigwait below sees them.
  sigset_t signals;
  sigemptyset(&signals);
  sigaddset(&signals, SIGTERM);
  sigaddset(&signals, SIGINT);
  pthread_sigmask(SIG_BLOCK, &signals, nullptr);
  egotwin::replay::Server server(o);
  std::cout << "egotwin serve: listening on http://" << a.listen.substr(0, a.listen.rfind(':')) << ":"
            << server.port() << " (data root " << a.data_root << ", state " << a.state_dir << ", "
            << a.workers << " worker(s)" << (o.token.empty() ? "" : ", token required")
            << (o.ray ? ", exports on Ray" + (a.ray_address.empty() ? std::string(" (local)") : " at " + a.ray_address)
                      : std::string())
            << ")" << std::endl;
  if (const auto& r = server.restored(); r.finished + r.requeued + r.partial_removed > 0)
    std::cout << "egotwin serve: from an earlier run: " << r.finished << " finished job(s) listed, " << r.requeued
              << " unfinished queued again, " << r.partial_removed << " partial file(s) of interrupted writes removed"
              << std::endl;
  int sig = 0;
  sigwait(&signals, &sig);
  std::cout << "egotwin serve: " << (sig == SIGTERM ? "SIGTERM" : "SIGINT") << ", draining" << std::endl;
  server.stop();
  std::cout << "egotwin serve: stopped" << std::endl;
  return 0;
}

}  // namespace

void addServeCommand(CLI::App& app, std::function<int()>& command) {
  auto args = std::make_shared<ServeArgs>();
  ServeArgs& serve = *args;
  auto* serve_cmd = app.add_subcommand(
      "serve", "serve batch jobs (replay, audit, render, export) over HTTP and live teleop over a WebSocket "
               "(docs/server.md)");
  serve_cmd->add_option("--listen", serve.listen, "HOST:PORT to listen on (port 0: any free port, printed)")
      ->capture_default_str();
  serve_cmd->add_option("--data-root", serve.data_root, "folder job logs are named relative to")->capture_default_str();
  serve_cmd->add_option("--state-dir", serve.state_dir, "folder the jobs and their artifacts persist in")
      ->capture_default_str();
  serve_cmd->add_option("--token-file", serve.token_file,
                        "file whose first line is the token every request must bring as 'Authorization: Bearer'");
  serve_cmd->add_option("--workers", serve.workers, "job worker threads (0: jobs stay queued)")
      ->check(CLI::Range(0, 64))
      ->capture_default_str();
  serve_cmd->add_option("--watchdog-ms", serve.watchdog_ms,
                        "a stream silent this long holds its last safe targets and says so (ms)")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  serve_cmd->add_option("--max-body", serve.max_body, "largest request body and stream message (bytes)")
      ->capture_default_str();
  serve_cmd->add_option("--max-streams", serve.max_streams, "open streams at most; beyond, an upgrade gets 503")
      ->check(CLI::PositiveNumber)
      ->capture_default_str();
  serve_cmd->add_option("--header-timeout-ms", serve.header_timeout_ms,
                        "a connection whose request head is not whole this long after it opened is dropped (ms)")
      ->check(CLI::Range(1.0, 60000.0))
      ->capture_default_str();
  serve_cmd->add_option("--backend", serve.backend,
                        "where export jobs run: local (the job workers) or ray (sharded over a Ray cluster by "
                        "python -m egotwin.ray, docs/scale-out.md)")
      ->check(CLI::IsMember({"local", "ray"}))
      ->capture_default_str();
  serve_cmd->add_option("--ray-address", serve.ray_address,
                        "with --backend ray: the cluster's address (auto: the one this machine is part of; "
                        "default: a local Ray)");
  serve_cmd->add_option("--ray-python", serve.ray_python,
                        "with --backend ray: a Python with the egotwin package and ray (default: the one beside "
                        "this egotwin, else python3)");
  serve_cmd->add_option("--ray-shards", serve.ray_shards,
                        "with --backend ray: shards per export job (0: the cluster's CPUs over 2)")
      ->check(CLI::NonNegativeNumber);
  serve_cmd->callback([args, &command] { command = [args] { return runServe(*args); }; });
}


}  // namespace egotwin::cli
