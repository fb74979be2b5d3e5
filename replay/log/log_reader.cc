#include <algorithm>
#include <cctype>
#include <charconv>
#include <cmath>
#include <numeric>
#include <stdexcept>

#include "replay/log/log_format.h"

namespace egotwin::replay::log_format {

using twin::HandSide;

namespace {

// Quaternions: |‖q‖ - 1| above this is an error; between kUnitExact and this
// they are normalised; below kUnitExact they are kept as read, so a log
// written and read again keeps its values bit for bit.
constexpr double kUnitTolerance = 1e-3;
constexpr double kUnitExact = 1e-12;
// s: a degree-declared glove stream whose values all stay within +-pi
// (deg) for longer than this looks like radians.
constexpr double kRadiansSpan = 1.0;

const char* const kMetaKeys[] = {"operator",    "robot",        "hand",          "source",
                                 "glove_scheme", "angle_units", "length_units", "xr_convention",
                                 "keypoint_frame", "synthetic"};

}  // namespace

const char* const kStreamNames[kLogStreams] = {"glove_left",       "glove_right", "controller_left",
                                               "controller_right", "headset",     "keypoints_left",
                                               "keypoints_right", "robot_state"};

bool isMetaKey(const std::string& key) {
  return std::find(std::begin(kMetaKeys), std::end(kMetaKeys), key) != std::end(kMetaKeys);
}

std::string trim(std::string_view s) {
  size_t b = 0, e = s.size();
  while (b < e && (s[b] == ' ' || s[b] == '\t')) ++b;
  while (e > b && (s[e - 1] == ' ' || s[e - 1] == '\t')) --e;
  return std::string(s.substr(b, e - b));
}

std::string formatNumber(double v) {
  // JSON readers take "-0" for the integer 0: keep the sign with "-0.0".
  if (v == 0 && std::signbit(v)) return "-0.0";
  char buf[64];
  const auto r = std::to_chars(buf, buf + sizeof buf, v);  // shortest text that reads back exactly
  return std::string(buf, r.ptr);
}

// "# key: value" at the top of a CSV: key is [A-Za-z0-9_.-]+.
bool metaComment(std::string_view body, std::string& key, std::string& value) {
  const size_t colon = body.find(':');
  if (colon == std::string_view::npos || colon == 0) return false;
  for (size_t i = 0; i < colon; ++i) {
    const char c = body[i];
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-')) return false;
  }
  key = std::string(body.substr(0, colon));
  value = trim(body.substr(colon + 1));
  return true;
}

void LogReader::setMeta(const std::string& key, const std::string& value, long line) {
  if (key == "type") fail(line, "metadata key 'type' is reserved");
  if (!meta_seen_.insert(key).second) fail(line, "metadata key '" + key + "' is given twice");
  LogMetadata& m = log_.meta;
  if (key == "operator") {
    m.operator_name = value;
  } else if (key == "robot") {
    m.robot = value;
  } else if (key == "hand") {
    m.hand = value;
  } else if (key == "source") {
    m.source = value;
  } else if (key == "glove_scheme") {
    try {
      m.glove_scheme = retarget::parseManusScheme(value);
    } catch (const std::invalid_argument& e) {
      fail(line, std::string("glove_scheme: ") + e.what());
    }
  } else if (key == "angle_units") {
    if (value != "deg")
      fail(line, "angle_units '" + value +
                     "' is not supported: expected deg. Manus ergonomics are degrees and the hand maps "
                     "take degrees, so a log in another unit would be retargeted wrongly without an "
                     "error; convert the glove values to degrees when writing the log");
    m.angle_units = value;
  } else if (key == "length_units") {
    if (value != "m")
      fail(line, "length_units '" + value + "' is not supported: expected m (positions are metres)");
    m.length_units = value;
  } else if (key == "xr_convention") {
    if (value != "openxr" && value != "unity")
      fail(line, "xr_convention '" + value + "' is not one of openxr, unity");
    m.xr_convention = value;
  } else if (key == "keypoint_frame") {
    if (value != "camera" && value != "headset" && value != "world" && value != "wrist")
      fail(line, "keypoint_frame '" + value + "' is not one of camera, headset, world, wrist");
    m.keypoint_frame = value;
  } else if (key == "synthetic") {
    if (value != "true" && value != "false")
      fail(line, "synthetic '" + value + "' is not true or false");
    m.synthetic = value == "true";
  } else {
    m.extra[key] = value;
  }
}

void LogReader::setTask(const std::string& text, long line) {
  if (task_seen_) fail(line, "a second task: a log holds one task instruction (use subtasks for steps)");
  task_seen_ = true;
  log_.task = text;
}

void LogReader::addGlove(HandSide side, double t, const retarget::GloveValues& v, long line) {
  const LogStream s = gloveStream(side);
  const retarget::GloveCheck check = retarget::checkGlove(v, kGlitchDeg);
  if (!check.ok) {
    auto& c = counts(s);
    if (c.glitches++ == 0) first_glitch_[side == HandSide::kLeft ? 0 : 1] = {line, check.reason};
  }
  log_.gloveOf(side).push_back({t, v});
  noteSample(s, line);
}

void LogReader::addController(HandSide side, const PoseSample& p, long line) {
  log_.controllerOf(side).push_back(p);
  noteSample(controllerStream(side), line);
}

void LogReader::addHeadset(const PoseSample& p, long line) {
  log_.headset.push_back(p);
  noteSample(LogStream::kHeadset, line);
}

void LogReader::addKeypoints(HandSide side, const KeypointSample& k, long line) {
  log_.keypointsOf(side).push_back(k);
  noteSample(keypointsStream(side), line);
}

void LogReader::setRobotJoints(std::vector<std::string> names, long line) {
  if (robot_joints_line_) fail(line, "a second robot_joints line (the first is line " +
                                         std::to_string(robot_joints_line_) + "): a log names its robot joints once");
  if (names.empty()) fail(line, "robot_joints names no joint");
  for (std::size_t i = 0; i < names.size(); ++i)
    for (std::size_t j = 0; j < i; ++j)
      if (names[i] == names[j]) fail(line, "robot_joints names '" + names[i] + "' twice");
  log_.robot_state.names = std::move(names);
  robot_joints_line_ = line;
}

void LogReader::addRobotState(RobotJointSample sample, long line) {
  if (!robot_joints_line_)
    fail(line, "a robot_state sample before the robot_joints line that names its joints");
  if (sample.position.size() != log_.robot_state.names.size())
    fail(line, "robot_state has " + std::to_string(sample.position.size()) + " positions; robot_joints (line " +
                   std::to_string(robot_joints_line_) + ") names " +
                   std::to_string(log_.robot_state.names.size()) + " joints");
  log_.robot_state.samples.push_back(std::move(sample));
  noteSample(LogStream::kRobotState, line);
}

void LogReader::addSubtask(double start, double end, std::string text, long line) {
  if (end < start)
    fail(line, "subtask ends (" + formatNumber(end) + " s) before it starts (" + formatNumber(start) + " s)");
  log_.subtasks.push_back({start, end, std::move(text)});
}

double LogReader::confidence(double c, long line) const {
  if (c < 0 || c > 1) fail(line, "keypoint confidence " + formatNumber(c) + " is outside [0, 1]");
  return c;
}

Eigen::Quaterniond LogReader::unitQuaternion(double x, double y, double z, double w, long line) {
  Eigen::Quaterniond q(w, x, y, z);
  const double n = q.norm();
  if (std::abs(n - 1) > kUnitTolerance)
    fail(line, "quaternion (x, y, z, w) = (" + formatNumber(x) + ", " + formatNumber(y) + ", " +
                   formatNumber(z) + ", " + formatNumber(w) + ") has norm " + formatNumber(n) +
                   ": expected a unit quaternion (within 1e-3)");
  if (std::abs(n - 1) > kUnitExact) {
    q.coeffs() /= n;
    ++pending_renormalised_;
  }
  return q;
}

void LogReader::chargeRenormalised(LogStream s) {
  counts(s).renormalised += pending_renormalised_;
  pending_renormalised_ = 0;
}

void LogReader::noteSample(LogStream s, long line) {
  lines_[streamIndex(s)].push_back(line);
  chargeRenormalised(s);
  ++counts(s).samples;
}

void LogReader::warn(long line, LogStream s, const std::string& what) {
  found_.warnings.push_back(name_ + (line > 0 ? ":" + std::to_string(line) : std::string()) + ": " +
                            toString(s) + ": " + what);
}

// Out-of-order samples are sorted (stably, so repeated times keep their
// file order); repeated times are counted. Both warn at their first line.
template <class Sample>
void LogReader::finishStream(std::vector<Sample>& samples, LogStream s) {
  std::vector<long>& lines = lines_[streamIndex(s)];
  auto& c = counts(s);
  long first_late = 0;
  for (size_t i = 1; i < samples.size(); ++i)
    if (samples[i].t < samples[i - 1].t && c.out_of_order++ == 0) first_late = lines[i];
  if (c.out_of_order > 0) {
    std::vector<size_t> order(samples.size());
    std::iota(order.begin(), order.end(), size_t{0});
    std::stable_sort(order.begin(), order.end(),
                     [&](size_t a, size_t b) { return samples[a].t < samples[b].t; });
    std::vector<Sample> sorted;
    std::vector<long> sorted_lines;
    sorted.reserve(samples.size());
    sorted_lines.reserve(samples.size());
    for (size_t i : order) {
      sorted.push_back(samples[i]);
      sorted_lines.push_back(lines[i]);
    }
    samples.swap(sorted);
    lines.swap(sorted_lines);
    warn(first_late, s,
         std::to_string(c.out_of_order) + " sample(s) earlier than the sample before them (the first here); "
         "sorted by t, stably");
  }
  long first_repeat = 0;
  for (size_t i = 1; i < samples.size(); ++i)
    if (samples[i].t == samples[i - 1].t && c.repeated_t++ == 0) first_repeat = lines[i];
  if (c.repeated_t > 0)
    warn(first_repeat, s,
         std::to_string(c.repeated_t) + " sample(s) repeat the previous sample's t (the first here); kept");
}

void LogReader::checkRadians(const std::vector<GloveSample>& samples, LogStream s) {
  if (samples.size() < 2 || samples.back().t - samples.front().t <= kRadiansSpan) return;
  for (const GloveSample& g : samples)
    for (double v : g.values)
      if (!(std::abs(v) < M_PI)) return;
  counts(s).looks_like_radians = true;
  warn(0, s,
       "every value stays within +-pi over " + formatNumber(samples.back().t - samples.front().t) +
           " s of samples: the stream looks like radians although angle_units is deg (or the glove never "
           "moved); convert to degrees if so");
}

TeleopLog LogReader::finish() {
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    finishStream(log_.gloveOf(side), gloveStream(side));
    finishStream(log_.controllerOf(side), controllerStream(side));
    finishStream(log_.keypointsOf(side), keypointsStream(side));
  }
  finishStream(log_.headset, LogStream::kHeadset);
  finishStream(log_.robot_state.samples, LogStream::kRobotState);
  for (HandSide side : {HandSide::kLeft, HandSide::kRight}) {
    const int i = side == HandSide::kLeft ? 0 : 1;
    const LogStream s = gloveStream(side);
    if (counts(s).glitches > 0)
      warn(first_glitch_[i].first, s,
           std::to_string(counts(s).glitches) + " sample(s) with a value beyond +-180 deg, glove glitches (the "
           "first here: " + first_glitch_[i].second + "); kept as read");
    checkRadians(log_.gloveOf(side), s);
  }
  if (report_) *report_ = std::move(found_);
  return std::move(log_);
}

HandSide parseSide(const LogReader& r, const std::string& text, long line) {
  if (text == "left") return HandSide::kLeft;
  if (text == "right") return HandSide::kRight;
  r.fail(line, "side '" + text + "' is not left or right");
}

retarget::GloveValues gloveOrFail(const LogReader& r, const std::vector<double>& values, long line) {
  try {
    return retarget::gloveFromValues(values);
  } catch (const retarget::GloveError& e) {
    r.fail(line, e.what());
  }
}

}  // namespace egotwin::replay::log_format
