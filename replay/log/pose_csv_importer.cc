// Headset and controller pose CSVs as XR apps write them: a row per frame,
// a time and, per tracked device, a position and a quaternion, in Unity's,
// OpenXR's or ROS's axes (docs/log-format.md, "Pose CSV").
#include <Eigen/Geometry>

#include <charconv>
#include <cmath>
#include <fstream>
#include <optional>

#include "replay/log/importer_common.h"
#include "retarget/xr_frames.h"

namespace egotwin::replay::importers {

using twin::HandSide;

namespace {

constexpr const char* kDevices[3] = {"headset", "left", "right"};
constexpr const char* kPoseFields[7] = {"x", "y", "z", "qx", "qy", "qz", "qw"};

// Which field of a row holds what: the time, then 7 per device (-1: absent).
struct ColumnMap {
  bool header = true;  // false: the file's first line is data (columns by index)
  int time = -1;
  std::array<std::array<int, 7>, 3> device{};  // [headset, left, right][x y z qx qy qz qw]
  std::array<bool, 3> present{};
  std::vector<std::string> names;  // every column, for messages ("column 3" without a header)
  std::string name(int column) const {
    return header ? "'" + names[static_cast<std::size_t>(column)] + "'" : "column " + std::to_string(column);
  }
};

std::vector<std::string_view> split(std::string_view line, char delimiter) {
  std::vector<std::string_view> out;
  for (;;) {
    const std::size_t at = line.find(delimiter);
    out.push_back(trim(line.substr(0, at)));
    if (at == std::string_view::npos) return out;
    line.remove_prefix(at + 1);
  }
}

bool allDigits(std::string_view s) {
  return !s.empty() && std::all_of(s.begin(), s.end(), [](char c) { return c >= '0' && c <= '9'; });
}

// `--columns` spec: `t=REF;headset=REF,...(7);left=...;right=...`, a REF a
// header name or a 0-based column index (indexes: a file without a header).
ColumnMap mapColumns(const std::string& path, const std::string& spec, const std::vector<std::string_view>& first) {
  ColumnMap m;
  m.names.assign(first.begin(), first.end());
  const auto resolve = [&](std::string_view ref) {
    if (!m.header) return allDigits(ref) ? std::stoi(std::string(ref)) : -2;
    for (std::size_t i = 0; i < first.size(); ++i)
      if (first[i] == ref) return static_cast<int>(i);
    return -1;
  };
  if (spec.empty()) {
    for (const char* t : {"t", "time", "timestamp"})
      if (m.time < 0) m.time = resolve(t);
    if (m.time < 0) throw LogError(path, 1, "no time column: expected 't', 'time' or 'timestamp' (or pass --columns)");
    for (int d = 0; d < 3; ++d) {
      std::vector<std::string> missing;
      for (int f = 0; f < 7; ++f) {
        const std::string name = std::string(kDevices[d]) + "_" + kPoseFields[f];
        m.device[d][f] = resolve(name);
        if (m.device[d][f] < 0) missing.push_back(name);
      }
      m.present[d] = missing.size() < 7;
      if (m.present[d] && !missing.empty())
        throw LogError(path, 1, std::string(kDevices[d]) + " pose: missing column(s) " + listNames(missing));
    }
    return m;
  }
  bool any_index = false, any_name = false;
  for (std::string_view entry : split(spec, ';'))
    for (std::string_view ref : split(entry.substr(entry.find('=') + 1), ',')) (allDigits(ref) ? any_index : any_name) = true;
  if (any_index && any_name)
    throw std::invalid_argument("--columns '" + spec + "' mixes header names and column indexes: use one or the other");
  m.header = !any_index;
  for (std::string_view entry : split(spec, ';')) {
    if (entry.empty()) continue;
    const std::size_t eq = entry.find('=');
    if (eq == std::string_view::npos)
      throw std::invalid_argument("--columns entry '" + std::string(entry) + "' is not KEY=REF (t, headset, left, right)");
    const std::string key(trim(entry.substr(0, eq)));
    const auto refs = split(entry.substr(eq + 1), ',');
    const auto column = [&](std::string_view ref) {
      const int c = resolve(ref);
      if (c < 0 || (!m.header && c >= static_cast<int>(first.size())))
        throw LogError(path, 1, "--columns " + key + ": no column " + (m.header ? "named '" : "") + std::string(ref) +
                                    (m.header ? "' in the header" : " (the first row has " + std::to_string(first.size()) + ")"));
      return c;
    };
    if (key == "t") {
      if (refs.size() != 1) throw std::invalid_argument("--columns t= takes one column, got " + std::to_string(refs.size()));
      m.time = column(refs[0]);
      continue;
    }
    int d = -1;
    for (int i = 0; i < 3; ++i)
      if (key == kDevices[i]) d = i;
    if (d < 0) throw std::invalid_argument("--columns key '" + key + "' is not one of t, headset, left, right");
    if (refs.size() != 7)
      throw std::invalid_argument("--columns " + key + "= takes 7 columns (x, y, z, qx, qy, qz, qw), got " +
                                  std::to_string(refs.size()));
    for (int f = 0; f < 7; ++f) m.device[d][f] = column(refs[static_cast<std::size_t>(f)]);
    m.present[d] = true;
  }
  if (m.time < 0) throw std::invalid_argument("--columns '" + spec + "' names no time column (t=...)");
  return m;
}

// s per unit of the time column.
double secondsPer(const std::string& units) {
  if (units == "ms") return 1e-3;
  if (units == "us") return 1e-6;
  if (units == "ticks") return 1e-7;  // .NET ticks, 100 ns
  return 1;
}

struct Counts {
  std::array<std::size_t, 3> untracked{};
  std::size_t no_headset = 0;
};

// The file's lines that are neither blank nor '#' comments, with their numbers.
std::vector<std::pair<long, std::string>> dataLines(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) throw LogError(path, 0, "cannot open the file");
  std::vector<std::pair<long, std::string>> lines;
  std::string text;
  for (long n = 1; std::getline(in, text); ++n) {
    if (n == 1 && text.rfind("\xEF\xBB\xBF", 0) == 0) text.erase(0, 3);  // UTF-8 byte order mark
    const std::string_view t = trim(text);
    if (!t.empty() && t.front() != '#') lines.emplace_back(n, std::string(t));
  }
  if (lines.empty()) throw LogError(path, 0, "the file is empty: expected a pose CSV");
  return lines;
}

// The first line's most frequent of ',', ';' and tab.
char delimiterOf(const std::string& first) {
  char delimiter = ',';
  std::size_t best = 0;
  for (char d : {',', ';', '\t'}) {
    const auto n = static_cast<std::size_t>(std::count(first.begin(), first.end(), d));
    if (n > best) best = n, delimiter = d;
  }
  return delimiter;
}

void stateAssumptions(TeleopLog& log, const ImportOptions& options, const ColumnMap& m, const Counts& counts,
                      std::size_t rows, const Warnings& warn) {
  log.meta.extra["pose_csv.convention"] = options.convention;
  log.meta.extra["pose_csv.time_units"] = options.time_units;
  if (!options.columns.empty()) log.meta.extra["pose_csv.columns"] = options.columns;
  const std::string axes = options.convention == "unity"  ? "Unity (left-handed: x right, y up, z forward)"
                           : options.convention == "ros" ? "ROS REP 103 (x forward, y left, z up)"
                                                         : "OpenXR (x right, y up, -z forward)";
  stateAssumption(log, "conventions", "poses in " + axes + " axes (--convention " + options.convention +
                                          "), world and device alike; stored in OpenXR axes; quaternions x, y, z, w");
  stateAssumption(log, "frames", m.present[0] ? "every device in the tracking space; controllers stored relative to "
                                                "the headset of the same row"
                                              : "no headset columns: controller poses taken as headset-relative already");
  stateAssumption(log, "units", "metres");
  stateAssumption(log, "time", std::string("the time column in ") +
                                   (options.time_units == "ticks" ? "ticks of 100 ns" : options.time_units) +
                                   ", from the first row");
  for (int d = 0; d < 3; ++d)
    if (counts.untracked[d])
      warn.add(std::string(kDevices[d]) + ": " + std::to_string(counts.untracked[d]) + " of " +
               std::to_string(rows) + " rows without a pose (empty, non-finite or zero quaternion; skipped)");
  if (counts.no_headset)
    warn.add(std::to_string(counts.no_headset) + " controller pose(s) in rows without a headset pose (skipped: "
             "they cannot be made headset-relative)");
}

}  // namespace

// Each device's pose is read in the file's world; controllers are stored
// relative to the headset of the same row, as the native log keeps them.
TeleopLog importPoseCsv(const std::string& path, const ImportOptions& options, const Warnings& warn) {
  const auto lines = dataLines(path);
  const char delimiter = delimiterOf(lines[0].second);
  const ColumnMap m = mapColumns(path, options.columns, split(lines[0].second, delimiter));
  if (!m.present[0] && !m.present[1] && !m.present[2])
    throw LogError(path, 1, "no device poses: expected headset_x ... headset_qw, left_x ..., right_x ... columns "
                            "(or pass --columns)");
  const std::size_t width = m.header ? m.names.size() : 0;

  TeleopLog log;
  log.file = path;
  log.meta.source = "pose-csv";
  log.meta.xr_convention = "openxr";
  Counts counts;
  std::vector<double> times;
  std::optional<long long> t0_int;
  double t0 = 0;
  const double scale = secondsPer(options.time_units);
  for (std::size_t r = m.header ? 1 : 0; r < lines.size(); ++r) {
    const long line = lines[r].first;
    const bool last = r + 1 == lines.size();
    const auto f = split(lines[r].second, delimiter);
    // A recording cut off mid-write ends in a short or half-written row.
    const auto bad = [&](const std::string& what) {
      if (!last) throw LogError(path, line, what);
      warn.add("the last line is truncated (" + what + "): dropped", line);
    };
    int needed = m.time;
    for (int d = 0; d < 3; ++d)
      if (m.present[d]) needed = std::max(needed, *std::max_element(m.device[d].begin(), m.device[d].end()));
    if (static_cast<int>(f.size()) <= needed || (width && f.size() < width)) {
      bad(std::to_string(f.size()) + " fields where " + std::to_string(std::max<std::size_t>(width, needed + 1)) +
          " are expected");
      break;
    }
    // Integer times (ticks, us) are differenced as integers: 6e17 ticks lose
    // microseconds in a double.
    const std::string_view tf = f[static_cast<std::size_t>(m.time)];
    long long ti = 0;
    double t = 0;
    const auto [end, ec] = std::from_chars(tf.data(), tf.data() + tf.size(), ti);
    if (ec == std::errc() && end == tf.data() + tf.size()) {
      if (times.empty()) t0_int = ti, t0 = static_cast<double>(ti);
      t = t0_int ? static_cast<double>(ti - *t0_int) * scale : (static_cast<double>(ti) - t0) * scale;
    } else if (parseNumber(tf, t) && std::isfinite(t)) {
      if (times.empty()) t0 = t;
      t = (t - t0) * scale;  // t0 is the first row's time, integer or not
    } else {
      bad("time " + m.name(m.time) + " '" + std::string(tf) + "' is not a number");
      break;
    }
    if (!times.empty() && t < times.back()) throw LogError(path, line, "time goes backwards: " + m.name(m.time) + " decreases");

    std::array<std::optional<Eigen::Isometry3d>, 3> pose;
    bool garbage = false;
    for (int d = 0; d < 3 && !garbage; ++d) {
      if (!m.present[d]) continue;
      std::array<double, 7> v{};
      bool tracked = true;
      for (int k = 0; k < 7; ++k) {
        const std::string_view field = f[static_cast<std::size_t>(m.device[d][k])];
        if (field.empty()) {
          tracked = false;
          continue;
        }
        if (!parseNumber(field, v[k])) {
          bad(std::string(kDevices[d]) + " " + kPoseFields[k] + " " + m.name(m.device[d][k]) + " '" +
              std::string(field) + "' is not a number");
          garbage = true;
          break;
        }
        tracked = tracked && std::isfinite(v[k]);
      }
      if (garbage) break;
      const Eigen::Quaterniond q(v[6], v[3], v[4], v[5]);
      const double norm = q.norm();
      if (!tracked || norm == 0) {
        ++counts.untracked[d];  // empty, non-finite or an all-zero quaternion: not tracked this frame
        continue;
      }
      if (std::abs(norm - 1) > 0.01)
        throw LogError(path, line, std::string(kDevices[d]) + " quaternion has norm " + number(norm) +
                                       ": expected a unit quaternion (qx, qy, qz, qw)");
      Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
      X.linear() = q.normalized().toRotationMatrix();
      X.translation() = Eigen::Vector3d(v[0], v[1], v[2]);
      pose[d] = toOpenXr(X, options.convention);
    }
    if (garbage) break;
    times.push_back(t);
    const auto sample = [&](const Eigen::Isometry3d& X) {
      PoseSample s;
      s.t = t;
      s.p = X.translation();
      s.q = Eigen::Quaterniond(X.linear()).normalized();
      return s;
    };
    if (pose[0]) log.headset.push_back(sample(*pose[0]));
    for (int d = 1; d < 3; ++d) {
      if (!pose[d]) continue;
      const HandSide side = d == 1 ? HandSide::kLeft : HandSide::kRight;
      if (!m.present[0]) log.controllerOf(side).push_back(sample(*pose[d]));
      else if (pose[0]) log.controllerOf(side).push_back(sample(pose[0]->inverse() * *pose[d]));
      else ++counts.no_headset;
    }
  }
  if (times.empty()) throw LogError(path, 0, "no data rows");

  const double rate = medianRate(times);
  if (rate > 0) log.meta.extra["rate_hz"] = number(rate);
  stateAssumptions(log, options, m, counts, times.size(), warn);
  return log;
}

}  // namespace egotwin::replay::importers
