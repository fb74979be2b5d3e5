// Private to replay/log/: what the importers (manus_csv_importer.cc,
// keypoints_csv_importer.cc, egodex_importer.cc) share: text helpers, the
// warnings they collect, the side of a one-hand file, and a CSV reader.
#pragma once

#include <Eigen/Geometry>

#include <array>
#include <cstddef>
#include <fstream>
#include <string>
#include <string_view>
#include <unordered_map>
#include <vector>

#include "replay/log/importers.h"

namespace egotwin::replay::importers {

inline constexpr std::array<twin::HandSide, 2> kBothSides = {twin::HandSide::kLeft, twin::HandSide::kRight};

std::string lower(std::string s);
// "%.9g": what metadata and messages record of a number.
std::string number(double v);
// "a, b, c" for an error message; long lists end in "... (N in all)".
std::string listNames(const std::vector<std::string>& names, std::size_t shown = 12);
// Without blanks (and a trailing '\r') around it and one pair of enclosing quotes.
std::string_view trim(std::string_view s);
// A whole field as a double ("nan" and "inf" included); false for anything else.
bool parseNumber(std::string_view s, double& v);
// Hz from the median positive step of sample times (s); 0 with fewer than two.
double medianRate(const std::vector<double>& times);

// Warnings are kept only when the caller asked for a report.
class Warnings {
 public:
  Warnings(const std::string& file, LogReadReport* report) : file_(file), report_(report) {}
  void add(const std::string& what, long line = 0) const {
    if (report_) report_->warnings.push_back(file_ + (line > 0 ? ":" + std::to_string(line) : "") + ": " + what);
  }

 private:
  const std::string& file_;
  LogReadReport* report_;
};

// Records what an importer assumed about its file under
// meta.extra["assumed.<topic>"] (importers.h, statedAssumptions).
void stateAssumption(TeleopLog& log, const std::string& topic, const std::string& text);

// The hand of a one-hand file: the options', else its name's; a LogError
// asking for --side when neither says.
twin::HandSide resolveSide(const std::string& path, const ImportOptions& options, const std::string& what);

// A CSV file read a row at a time (exports run to tens of thousands of rows
// of hundreds of columns). The delimiter is the header's most frequent of
// ',', ';' and tab; fields are trimmed and lose one pair of enclosing quotes.
class CsvReader {
 public:
  // Reads the header; a LogError for a missing or empty file or a column
  // named twice.
  explicit CsvReader(std::string path);

  const std::string& path() const { return path_; }
  const std::vector<std::string>& header() const { return header_; }
  long line() const { return line_no_; }
  // The column's index, or -1.
  int column(const std::string& name) const {
    const auto it = index_.find(name);
    return it == index_.end() ? -1 : it->second;
  }

  // Moves to the next data row (blank lines skipped); false at the end. A
  // row with fewer fields than the header, or extra non-empty ones, is a
  // LogError.
  bool next();

  std::string_view field(int column) const { return fields_[static_cast<std::size_t>(column)]; }
  // The field as a number; a LogError naming the column otherwise.
  double number(int column) const;

  [[noreturn]] void fail(const std::string& what) const { throw LogError(path_, line_no_, what); }

 private:
  bool readLine();
  void split();

  std::string path_;
  std::ifstream in_;
  char delimiter_ = ',';
  std::string line_;
  long line_no_ = 0;
  std::vector<std::string> header_;
  std::unordered_map<std::string, int> index_;
  std::vector<std::string_view> fields_;  // into line_
};

// The pose in OpenXR axes (x right, y up, -z forward, right-handed), world
// and body alike, from "unity", "ros" (REP 103) or "openxr" axes.
Eigen::Isometry3d toOpenXr(const Eigen::Isometry3d& X, const std::string& convention);

// The pose as a log sample at t (s), its quaternion normalised.
PoseSample poseSample(double t, const Eigen::Isometry3d& X);

// One reader per format; each fills `warn` and returns the log.
TeleopLog importManusCsv(const std::string& path, const ImportOptions& options, const Warnings& warn);
TeleopLog importKeypointsCsv(const std::string& path, const ImportOptions& options, const Warnings& warn);
TeleopLog importEgoDex(const std::string& path, const ImportOptions& options, const Warnings& warn);
TeleopLog importNpy(const std::string& path, const ImportOptions& options, const Warnings& warn);
TeleopLog importPoseCsv(const std::string& path, const ImportOptions& options, const Warnings& warn);
TeleopLog importAriaMps(const std::string& path, const ImportOptions& options, const Warnings& warn);
TeleopLog importRosbag2(const std::string& path, const ImportOptions& options, const Warnings& warn);

}  // namespace egotwin::replay::importers
