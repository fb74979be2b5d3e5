// Shared by the benchmarks of egotwin-bench: timing and order statistics.
#pragma once

#include <nlohmann/json.hpp>

#include <algorithm>
#include <chrono>
#include <functional>
#include <string>
#include <vector>

namespace egotwin::bench {

using Clock = std::chrono::steady_clock;

inline double elapsedUs(Clock::time_point start) {
  return std::chrono::duration<double, std::micro>(Clock::now() - start).count();
}

// The q-quantile (0..1) of the samples (reorders them).
inline double quantile(std::vector<double>& v, double q) {
  if (v.empty()) return 0;
  const size_t k = std::min(v.size() - 1, static_cast<size_t>(q * (v.size() - 1) + 0.5));
  std::nth_element(v.begin(), v.begin() + k, v.end());
  return v[k];
}

// Median wall time of `fn` in microseconds over `reps` calls.
inline double medianUs(int reps, const std::function<void()>& fn) {
  std::vector<double> t(reps);
  for (int i = 0; i < reps; ++i) {
    const auto start = Clock::now();
    fn();
    t[i] = elapsedUs(start);
  }
  return quantile(t, 0.5);
}

// The peers' venv python (tests/bench/peers/): $EGOTWIN_PEERS_PYTHON, else
// the build folder's venvs/peers.
std::string peersPython();

// A script run for its JSON: stdout parsed as one object (from its first
// '{'), the script's stderr passed through to ours, never into the JSON.
struct ScriptJson {
  int status = 0;
  bool parsed = false;
  nlohmann::json out;  // the object when parsed
  std::string output;  // what stdout held
};
ScriptJson runJsonScript(const std::string& command);

nlohmann::json benchTwin();
nlohmann::json benchIk();
nlohmann::json benchRetarget();
nlohmann::json benchReplay();
nlohmann::json benchAudit();
nlohmann::json benchRender();  // an error object where EGL is unavailable or not built
nlohmann::json benchExport();  // the same
nlohmann::json benchStream();  // 4 WebSocket streams at 100 Hz; EGOTWIN_BENCH_STREAM_S bounds it (default 60 s)

}  // namespace egotwin::bench
