// What the log and importer tests share: the message of a LogError, text
// searches, the egotwin command line.
#pragma once

#include <gtest/gtest.h>

#include <nlohmann/json.hpp>

#include <filesystem>
#include <fstream>
#include <functional>
#include <string>
#include <vector>

#include "replay/log/teleop_log.h"
#include "tests/support/test_support.h"

namespace egotwin::test {

// The message of the LogError `f` throws ("" and a failure when none).
inline std::string logError(const std::function<void()>& f) {
  try {
    f();
  } catch (const replay::LogError& e) {
    return e.what();
  }
  ADD_FAILURE() << "no LogError";
  return "";
}

inline bool contains(const std::string& text, const std::string& part) { return text.find(part) != std::string::npos; }

inline bool anyContains(const std::vector<std::string>& lines, const std::string& part) {
  for (const auto& l : lines)
    if (contains(l, part)) return true;
  return false;
}

// A shell command running the built egotwin with `args`.
inline std::string egotwinCommand(const std::string& args) { return "'" + egotwinBinary() + "' " + args; }

// `egotwin replay LOG --no-physics` into dir/replay, then `egotwin audit LOG`
// into dir/audit, as a user runs them on an imported log; returns the
// replay's summary.json (null, and a failure, when either command fails).
inline nlohmann::json replayAndAudit(const std::string& log, const std::filesystem::path& dir) {
  std::string out;
  const std::filesystem::path replay = dir / "replay";
  if (run(egotwinCommand("replay " + shellQuote(log) + " --no-physics --out " + shellQuote(replay.string())), out) != 0) {
    ADD_FAILURE() << "replay failed: " << out;
    return nullptr;
  }
  if (run(egotwinCommand("audit " + shellQuote(log) + " --out " + shellQuote((dir / "audit").string())), out) != 0) {
    ADD_FAILURE() << "audit failed: " << out;
    return nullptr;
  }
  std::ifstream in(replay / "summary.json");
  return nlohmann::json::parse(in);
}

}  // namespace egotwin::test
