#include "replay/server/ray_backend.h"

#include <fcntl.h>
#include <poll.h>
#include <signal.h>
#include <sys/prctl.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cerrno>
#include <chrono>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>

#include "replay/commands/options.h"

namespace egotwin::replay {

namespace fs = std::filesystem;

namespace {

std::string number(double v) {
  std::ostringstream s;
  s.precision(17);
  s << v;
  return s.str();
}

// The command line words of what a job can set (jobs.cc exportJob), as
// `egotwin export` takes them; the launcher passes them to every shard.
std::vector<std::string> exportWords(const ExportCommand& c) {
  const ExportCommand d;  // the defaults, left out
  std::vector<std::string> w;
  auto add = [&](const std::string& flag, const std::string& value) {
    w.push_back(flag);
    w.push_back(value);
  };
  if (!c.replay.robot.robot.empty()) add("--robot", c.replay.robot.robot);
  if (!c.replay.mapping.empty()) add("--mapping", c.replay.mapping);
  if (!c.replay.calibration.empty()) add("--calibration", c.replay.calibration);
  if (c.replay.rate != d.replay.rate) add("--rate", number(c.replay.rate));
  if (c.replay.no_physics) w.push_back("--no-physics");
  if (c.replay.repair) w.push_back("--repair");
  if (c.format != d.format) add("--format", choiceName(c.format));
  if (c.fps != d.fps) add("--fps", number(c.fps));
  if (!c.cameras.empty()) add("--cameras", c.cameras);
  if (c.embodiment != d.embodiment) add("--embodiment", choiceName(c.embodiment));
  if (c.scene != d.scene) add("--scene", c.scene);
  if (c.overlay != d.overlay) add("--overlay", choiceName(c.overlay));
  if (c.video_codec != d.video_codec) add("--video-codec", choiceName(c.video_codec));
  if (c.lod != d.lod) add("--lod", number(c.lod));
  if (c.duration != d.duration) add("--duration", number(c.duration));
  return w;
}

// A child process whose stdout and stderr come through one pipe; it is
// killed with the server (PR_SET_PDEATHSIG) and by kill().
class Launcher {
 public:
  explicit Launcher(const std::vector<std::string>& argv) {
    int fds[2];
    if (::pipe2(fds, O_CLOEXEC) != 0) throw std::runtime_error(std::string("pipe: ") + std::strerror(errno));
    const pid_t parent = ::getpid();
    pid_ = ::fork();
    if (pid_ < 0) throw std::runtime_error(std::string("fork: ") + std::strerror(errno));
    if (pid_ == 0) {
      ::prctl(PR_SET_PDEATHSIG, SIGKILL);
      if (::getppid() != parent) ::_exit(127);
      ::setpgid(0, 0);  // its own group: kill() reaches whatever it started here
      ::dup2(fds[1], 1);
      ::dup2(fds[1], 2);
      std::vector<char*> args;
      for (const auto& a : argv) args.push_back(const_cast<char*>(a.c_str()));
      args.push_back(nullptr);
      ::execvp(args[0], args.data());
      const std::string why = "cannot run " + argv[0] + ": " + std::strerror(errno) + "\n";
      (void)!::write(2, why.data(), why.size());
      ::_exit(127);
    }
    ::close(fds[1]);
    fd_ = fds[0];
  }
  ~Launcher() {
    if (pid_ > 0) {
      kill();
      wait();
    }
    if (fd_ >= 0) ::close(fd_);
  }

  // The next whole line within `timeout_ms`; false at the end of output
  // (`line` empty) or on timeout (`line` untouched).
  bool readLine(std::string& line, int timeout_ms, bool& ended) {
    ended = false;
    for (;;) {
      const std::size_t nl = buffer_.find('\n');
      if (nl != std::string::npos) {
        line = buffer_.substr(0, nl);
        buffer_.erase(0, nl + 1);
        return true;
      }
      pollfd p{fd_, POLLIN, 0};
      const int r = ::poll(&p, 1, timeout_ms);
      if (r == 0) return false;
      if (r < 0 && errno == EINTR) continue;
      char chunk[4096];
      const ssize_t n = r < 0 ? -1 : ::read(fd_, chunk, sizeof chunk);
      if (n <= 0) {
        ended = true;
        line = buffer_;
        buffer_.clear();
        return !line.empty();
      }
      buffer_.append(chunk, std::size_t(n));
    }
  }
  void kill() {
    if (pid_ > 0) ::kill(-pid_, SIGTERM);
  }
  int wait() {
    int status = 0;
    while (pid_ > 0 && ::waitpid(pid_, &status, 0) < 0 && errno == EINTR) {
    }
    pid_ = -1;
    return WIFEXITED(status) ? WEXITSTATUS(status) : 128 + WTERMSIG(status);
  }

 private:
  pid_t pid_ = -1;
  int fd_ = -1;
  std::string buffer_;
};

}  // namespace

nlohmann::json runExportOnRay(const ExportCommand& c, const std::string& out, const CommandHooks& hooks,
                              const RayBackend& ray) {
  checkOptions(c);
  if (c.format != ExportCommand{}.format)
    throw std::runtime_error("the Ray backend writes LeRobot v3.0 (the shards' merge); options.format must be lerobot");
  // The manifest beside the job's folder: absolute paths, so the cluster
  // reads the same logs.
  const fs::path dataset = fs::absolute(out);
  const fs::path manifest = dataset.string() + ".manifest.txt";
  {
    std::ofstream m(manifest);
    const std::vector<std::string> logs = c.manifest.empty() ? c.logs : std::vector<std::string>{};
    for (const auto& l : logs) m << '"' << fs::absolute(l).string() << "\"\n";
    if (!m) throw std::runtime_error(manifest.string() + ": cannot write the job's manifest");
  }
  std::vector<std::string> argv = {ray.python, "-u", "-m", "egotwin.ray", "export", manifest.string(), "--out",
                                   dataset.string()};
  if (!ray.address.empty()) argv.insert(argv.end(), {"--address", ray.address});
  if (ray.shards > 0) argv.insert(argv.end(), {"--shards", std::to_string(ray.shards)});
  for (auto& w : exportWords(c)) argv.push_back(std::move(w));

  std::error_code ec;
  fs::remove(dataset, ec);  // the merge builds it whole beside its place
  Launcher launcher(argv);
  std::string line, last, tail;
  std::size_t shards = 0, whole = 0;
  bool ended = false;
  while (!ended) {
    if (hooks.cancelled && hooks.cancelled()) {
      launcher.kill();
      launcher.wait();
      fs::remove(manifest, ec);
      throw CommandCancelled();
    }
    if (!launcher.readLine(line, 200, ended)) continue;
    if (hooks.out) *hooks.out << line << "\n";
    tail += line + "\n";
    if (tail.size() > 4000) tail.erase(0, tail.size() - 4000);
    if (!line.empty() && line[0] == '{') last = line;  // the summary, the launcher's last word
    // "egotwin.ray: 4 logs in 2 shards on ..." and "egotwin.ray: shard i/N whole in ..."
    if (const auto at = line.find(" shards on "); at != std::string::npos && shards == 0)
      shards = std::stoul(line.substr(line.rfind(' ', at - 1) + 1));
    if (line.find(" whole in ") != std::string::npos && shards > 0 && hooks.progress)
      hooks.progress("export on Ray (shards)", ++whole, shards);
  }
  const int status = launcher.wait();
  fs::remove(manifest, ec);
  if (status != 0)
    throw std::runtime_error("the Ray launcher (" + ray.python + " -m egotwin.ray) exited with " +
                             std::to_string(status) + ":\n" + tail);
  try {
    return nlohmann::json::parse(last);
  } catch (const nlohmann::json::exception&) {
    throw std::runtime_error("the Ray launcher ended without its summary:\n" + tail);
  }
}

}  // namespace egotwin::replay
