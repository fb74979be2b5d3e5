#include "replay/log/importers.h"

#include <cctype>
#include <cmath>
#include <filesystem>
#include <initializer_list>
#include <stdexcept>

#include "replay/log/importer_common.h"

namespace egotwin::replay {

namespace fs = std::filesystem;
using importers::kBothSides;
using importers::number;
using twin::HandSide;

const char* toString(ImportFormat format) {
  switch (format) {
    case ImportFormat::kManusCsv: return "manus-csv";
    case ImportFormat::kEgoDex: return "egodex";
    case ImportFormat::kKeypointsCsv: return "keypoints-csv";
    case ImportFormat::kNpy: return "npy";
    case ImportFormat::kPoseCsv: return "pose-csv";
    case ImportFormat::kAriaMps: return "aria-mps";
    case ImportFormat::kRosbag2: return "rosbag2";
  }
  return "?";
}

ImportFormat parseImportFormat(const std::string& text) {
  for (ImportFormat f : {ImportFormat::kManusCsv, ImportFormat::kEgoDex, ImportFormat::kKeypointsCsv,
                         ImportFormat::kNpy, ImportFormat::kPoseCsv, ImportFormat::kAriaMps, ImportFormat::kRosbag2})
    if (text == toString(f)) return f;
  throw std::invalid_argument("unknown import format '" + text +
                              "' (valid: manus-csv, egodex, keypoints-csv, npy, pose-csv, aria-mps, rosbag2)");
}

std::optional<HandSide> sideFromFileName(const std::string& path) {
  const std::string stem = fs::path(path).stem().string();
  const std::string low = importers::lower(stem);
  const auto endsWith = [&](const std::string& suffix) {
    return low.size() >= suffix.size() && low.compare(low.size() - suffix.size(), suffix.size(), suffix) == 0;
  };
  for (const char* sep : {"_", "-"}) {
    if (endsWith(std::string(sep) + "l")) return HandSide::kLeft;
    if (endsWith(std::string(sep) + "r")) return HandSide::kRight;
  }
  for (HandSide side : kBothSides) {
    const std::string word = twin::toString(side);
    if (!endsWith(word)) continue;
    const std::size_t at = stem.size() - word.size();
    if (at == 0) return side;
    const auto before = static_cast<unsigned char>(stem[at - 1]);
    const auto initial = static_cast<unsigned char>(stem[at]);
    // Its own word: after a non-letter ("glove-left", "take3right") or a
    // camel-case boundary ("gloveLeft"); "upright" is not one.
    if (!std::isalpha(before) || (std::islower(before) && std::isupper(initial))) return side;
  }
  return std::nullopt;
}

TeleopLog importLog(const std::string& path, ImportFormat format, const ImportOptions& options,
                    LogReadReport* report) {
  if (!(options.fps >= 0) || !std::isfinite(options.fps))
    throw std::invalid_argument("ImportOptions::fps must be finite and >= 0 (0: unset), got " + number(options.fps));
  if (!(options.min_confidence >= 0 && options.min_confidence <= 1))
    throw std::invalid_argument("ImportOptions::min_confidence must be in [0, 1], got " +
                                number(options.min_confidence));
  const auto oneOf = [](const std::string& what, const std::string& value, std::initializer_list<const char*> valid) {
    std::string names;
    for (const char* v : valid) {
      if (value == v) return;
      names += (names.empty() ? "" : ", ") + std::string(v);
    }
    throw std::invalid_argument("ImportOptions::" + what + " '" + value + "' is not one of " + names);
  };
  oneOf("frame", options.frame, {"wrist", "camera", "headset"});
  oneOf("convention", options.convention, {"unity", "openxr", "ros"});
  oneOf("time_units", options.time_units, {"s", "ms", "us", "ticks"});
  if (report) *report = LogReadReport{};
  const importers::Warnings warn(path, report);
  TeleopLog log;
  switch (format) {
    case ImportFormat::kManusCsv: log = importers::importManusCsv(path, options, warn); break;
    case ImportFormat::kEgoDex: log = importers::importEgoDex(path, options, warn); break;
    case ImportFormat::kKeypointsCsv: log = importers::importKeypointsCsv(path, options, warn); break;
    case ImportFormat::kNpy: log = importers::importNpy(path, options, warn); break;
    case ImportFormat::kPoseCsv: log = importers::importPoseCsv(path, options, warn); break;
    case ImportFormat::kAriaMps: log = importers::importAriaMps(path, options, warn); break;
    case ImportFormat::kRosbag2: log = importers::importRosbag2(path, options, warn); break;
  }
  if (report) {
    report->of(LogStream::kHeadset).samples = log.headset.size();
    report->of(LogStream::kRobotState).samples = log.robot_state.samples.size();
    for (HandSide side : kBothSides) {
      report->of(gloveStream(side)).samples = log.gloveOf(side).size();
      report->of(controllerStream(side)).samples = log.controllerOf(side).size();
      report->of(keypointsStream(side)).samples = log.keypointsOf(side).size();
      for (const GloveSample& g : log.gloveOf(side))
        if (!retarget::checkGlove(g.values).ok) ++report->of(gloveStream(side)).glitches;
    }
  }
  return log;
}

}  // namespace egotwin::replay
