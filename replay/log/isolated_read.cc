#include "replay/log/isolated_read.h"

#include <poll.h>
#include <signal.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cctype>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>

namespace egotwin::replay::importers {

namespace {

// The child's answer: 'O', the warning count as text and '\n', each
// warning ('\n'-free) and '\n', then the log; or 'E' and the error message.
void writeAll(int fd, const std::string& s) {
  std::size_t at = 0;
  while (at < s.size()) {
    const ssize_t n = ::write(fd, s.data() + at, s.size() - at);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) return;
    at += static_cast<std::size_t>(n);
  }
}

std::string oneLine(std::string s) {
  for (char& c : s)
    if (c == '\n' || c == '\r') c = ' ';
  return s;
}

// "path:line: what" or "path: what" as (line, what); other text as it is.
std::pair<long, std::string> located(const std::string& path, const std::string& text) {
  const std::string prefix = path + ":";
  if (text.rfind(prefix, 0) != 0) return {0, text};
  std::string what = text.substr(prefix.size());
  long line = 0;
  if (!what.empty() && std::isdigit(static_cast<unsigned char>(what[0]))) {
    line = std::stol(what);
    what = what.substr(what.find(':') + 1);
  }
  if (!what.empty() && what[0] == ' ') what.erase(0, 1);
  return {line, what};
}

// The child's address space may grow by this much: HDF5 allocates what a
// crafted file's sizes claim, and a failed allocation is its error, where
// an unbounded one would take the machine's memory.
constexpr unsigned long long kChildMemoryBudget = 1ull << 30;  // bytes: 25 times a 5-minute episode

// The address space in use (bytes, from /proc/self/statm), 0 if unknown.
unsigned long long addressSpaceInUse() {
  std::FILE* f = std::fopen("/proc/self/statm", "r");
  if (!f) return 0;
  unsigned long long pages = 0;
  const int got = std::fscanf(f, "%llu", &pages);
  std::fclose(f);
  return got == 1 ? pages * static_cast<unsigned long long>(::sysconf(_SC_PAGESIZE)) : 0;
}

}  // namespace

TeleopLog readIsolated(const std::string& path, double timeout_s, const Warnings& warn,
                       const std::function<TeleopLog(const Warnings&)>& read) {
  if (timeout_s <= 0) return read(warn);
  int fds[2];
  if (::pipe(fds) != 0) throw LogError(path, 0, std::string("cannot make a pipe to read it in: ") + std::strerror(errno));
  const pid_t pid = ::fork();
  if (pid < 0) {
    ::close(fds[0]);
    ::close(fds[1]);
    throw LogError(path, 0, std::string("cannot fork to read it in: ") + std::strerror(errno));
  }
  if (pid == 0) {
    ::close(fds[0]);
    // Relative to what is mapped already (a sanitized build maps terabytes
    // of shadow memory before main).
    if (const unsigned long long used = addressSpaceInUse()) {
      const rlimit limit{used + kChildMemoryBudget, used + kChildMemoryBudget};
      ::setrlimit(RLIMIT_AS, &limit);
    }
    std::string answer;
    try {
      LogReadReport report;
      const Warnings child_warn(path, &report);
      const TeleopLog log = read(child_warn);
      answer = "O" + std::to_string(report.warnings.size()) + "\n";
      for (const std::string& w : report.warnings) answer += oneLine(w) + "\n";
      answer += formatLog(log, LogEncoding::kJsonLines);
    } catch (const std::exception& e) {
      answer = std::string("E") + e.what();
    }
    writeAll(fds[1], answer);
    ::_exit(0);  // no destructors or atexit handlers of the parent's state
  }
  ::close(fds[1]);
  std::string got;
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  bool timed_out = false;
  char buf[65536];
  while (true) {
    const auto left = std::chrono::duration_cast<std::chrono::milliseconds>(deadline - std::chrono::steady_clock::now());
    if (left.count() <= 0) {
      timed_out = true;
      break;
    }
    pollfd p{fds[0], POLLIN, 0};
    const int ready = ::poll(&p, 1, static_cast<int>(left.count()));
    if (ready < 0 && errno == EINTR) continue;
    if (ready == 0) continue;  // the deadline is checked above
    const ssize_t n = ::read(fds[0], buf, sizeof buf);
    if (n < 0 && errno == EINTR) continue;
    if (n <= 0) break;  // the child is done
    got.append(buf, static_cast<std::size_t>(n));
  }
  ::close(fds[0]);
  if (timed_out) ::kill(pid, SIGKILL);
  int status = 0;
  while (::waitpid(pid, &status, 0) < 0 && errno == EINTR) {
  }
  if (timed_out)
    throw LogError(path, 0, "its reader did not finish in " + number(timeout_s) +
                                " s and was stopped (a damaged or crafted file can hang the HDF5 library; "
                                "docs/fuzzing.md)");
  if (got.empty())
    throw LogError(path, 0, "its reader ended without an answer (" +
                                (WIFSIGNALED(status) ? "signal " + std::to_string(WTERMSIG(status))
                                                     : "exit " + std::to_string(WEXITSTATUS(status))) +
                                "): a damaged or crafted file can crash the HDF5 library (docs/fuzzing.md)");
  if (got[0] == 'E') {
    const auto [line, what] = located(path, got.substr(1));
    throw LogError(path, line, what);
  }
  std::size_t at = got.find('\n');
  const std::size_t count = std::stoul(got.substr(1, at - 1));
  for (std::size_t i = 0; i < count; ++i) {
    const std::size_t end = got.find('\n', at + 1);
    const auto [line, what] = located(path, got.substr(at + 1, end - at - 1));
    warn.add(what, line);
    at = end;
  }
  TeleopLog log = parseLog(std::string_view(got).substr(at + 1), LogEncoding::kJsonLines, path);
  log.file = path;
  return log;
}

}  // namespace egotwin::replay::importers
