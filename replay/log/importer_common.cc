#include "replay/log/importer_common.h"

#include <algorithm>
#include <cctype>
#include <charconv>
#include <cstdio>

#include "retarget/xr_frames.h"

namespace egotwin::replay::importers {

using twin::HandSide;

// Unity mirrors z (S X S, S = diag(1, 1, -1)); ROS (REP 103: x forward,
// y left, z up) is a rotation, R = robotFromOpenXr()ᵀ: R X Rᵀ.
Eigen::Isometry3d toOpenXr(const Eigen::Isometry3d& X, const std::string& convention) {
  if (convention == "unity") return retarget::unityToOpenXr(X);
  if (convention == "ros") {
    const Eigen::Matrix3d R = retarget::robotFromOpenXr().transpose();
    Eigen::Isometry3d out = Eigen::Isometry3d::Identity();
    out.linear() = R * X.linear() * R.transpose();
    out.translation() = R * X.translation();
    return out;
  }
  return X;
}

PoseSample poseSample(double t, const Eigen::Isometry3d& X) {
  PoseSample p;
  p.t = t;
  p.p = X.translation();
  p.q = Eigen::Quaterniond(X.linear()).normalized();
  return p;
}

std::string lower(std::string s) {
  for (char& c : s) c = static_cast<char>(std::tolower(static_cast<unsigned char>(c)));
  return s;
}

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%.9g", v);
  return buf;
}

// "a, b, c" for an error message; long lists end in "... (N in all)".
std::string listNames(const std::vector<std::string>& names, std::size_t shown) {
  std::string s;
  for (std::size_t i = 0; i < names.size() && i < shown; ++i) s += (i ? ", " : "") + names[i];
  if (names.size() > shown) s += ", ... (" + std::to_string(names.size()) + " in all)";
  return s;
}

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t' || s.back() == '\r')) s.remove_suffix(1);
  if (s.size() >= 2 && s.front() == '"' && s.back() == '"') s = s.substr(1, s.size() - 2);
  return s;
}

// A whole field as a double ("nan" and "inf" included); false for anything else.
bool parseNumber(std::string_view s, double& v) {
  if (!s.empty() && s.front() == '+') s.remove_prefix(1);
  if (s.empty()) return false;
  const auto [end, ec] = std::from_chars(s.data(), s.data() + s.size(), v);
  return ec == std::errc() && end == s.data() + s.size();
}

// Hz from the median positive step of sample times (s); 0 with fewer than two.
double medianRate(const std::vector<double>& times) {
  std::vector<double> steps;
  for (std::size_t i = 1; i < times.size(); ++i)
    if (times[i] > times[i - 1]) steps.push_back(times[i] - times[i - 1]);
  if (steps.empty()) return 0;
  auto mid = steps.begin() + static_cast<std::ptrdiff_t>(steps.size() / 2);
  std::nth_element(steps.begin(), mid, steps.end());
  return 1.0 / *mid;
}

void stateAssumption(TeleopLog& log, const std::string& topic, const std::string& text) {
  log.meta.extra[kAssumedPrefix + topic] = text;
}

HandSide resolveSide(const std::string& path, const ImportOptions& options, const std::string& what) {
  if (options.side) return *options.side;
  if (const auto side = sideFromFileName(path)) return *side;
  throw LogError(path, 0,
                 what + " holds one hand and its name does not say which (no _L/_R or left/right before the "
                        "extension): pass --side left or --side right");
}

CsvReader::CsvReader(std::string path) : path_(std::move(path)), in_(path_, std::ios::binary) {
  if (!in_) throw LogError(path_, 0, "cannot open the file");
  if (!readLine()) throw LogError(path_, 0, "the file is empty: expected a header line");
  if (line_.rfind("\xEF\xBB\xBF", 0) == 0) line_.erase(0, 3);  // UTF-8 byte order mark
  std::size_t best = 0;
  for (char d : {',', ';', '\t'}) {
    const auto n = static_cast<std::size_t>(std::count(line_.begin(), line_.end(), d));
    if (n > best) best = n, delimiter_ = d;
  }
  split();
  for (std::size_t i = 0; i < fields_.size(); ++i) {
    header_.emplace_back(fields_[i]);
    if (header_.back().empty()) continue;
    if (!index_.emplace(header_.back(), static_cast<int>(i)).second)
      fail("column '" + header_.back() + "' appears twice in the header");
  }
}

bool CsvReader::next() {
  while (readLine()) {
    if (trim(line_).empty()) continue;
    split();
    if (fields_.size() < header_.size())
      fail("short row: " + std::to_string(fields_.size()) + " fields where the header has " +
           std::to_string(header_.size()));
    for (std::size_t i = header_.size(); i < fields_.size(); ++i)
      if (!fields_[i].empty())
        fail("row has " + std::to_string(fields_.size()) + " fields where the header has " +
             std::to_string(header_.size()));
    return true;
  }
  return false;
}

double CsvReader::number(int column) const {
  double v = 0;
  if (!parseNumber(field(column), v))
    fail("column '" + header_[static_cast<std::size_t>(column)] + "': '" + std::string(field(column)) +
         "' is not a number");
  return v;
}

bool CsvReader::readLine() {
  if (!std::getline(in_, line_)) return false;
  ++line_no_;
  return true;
}

void CsvReader::split() {
  fields_.clear();
  std::string_view rest(line_);
  for (;;) {
    const std::size_t at = rest.find(delimiter_);
    fields_.push_back(trim(rest.substr(0, at)));
    if (at == std::string_view::npos) break;
    rest.remove_prefix(at + 1);
  }
}

}  // namespace egotwin::replay::importers
