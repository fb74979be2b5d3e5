// The writer of native logs: the streams merged by time, numbers as the
// shortest text that reads back to the same double.
#include <nlohmann/json.hpp>

#include <array>
#include <cmath>
#include <stdexcept>

#include "replay/log/log_format.h"
#include "twin/atomic_file.h"

namespace egotwin::replay {

using log_format::formatNumber;
using log_format::isMetaKey;
using log_format::metaComment;
using nlohmann::json;
using twin::HandSide;

namespace {

void checkFinite(double v, const std::string& what) {
  if (!std::isfinite(v)) throw std::invalid_argument("cannot write " + what + ": not a finite number");
}

std::string jsonString(const std::string& s) {
  try {
    return json(s).dump();
  } catch (const json::exception& e) {
    throw std::invalid_argument("cannot write text '" + s + "' as JSON: " + e.what());
  }
}

// One sample of any stream, formatted as a line.
class LineWriter {
 public:
  explicit LineWriter(LogEncoding e) : json_(e == LogEncoding::kJsonLines) {}

  void glove(std::string& out, HandSide side, const GloveSample& g) const {
    const std::string what = std::string("glove_") + twin::toString(side) + " at t = " + formatNumber(g.t);
    start(out, "glove", side, g.t, what);
    if (json_) out += ", \"values\": [";
    for (int i = 0; i < retarget::kGloveValues; ++i) {
      checkFinite(g.values[i], what);
      if (json_) out += i ? ", " : "";
      else out += ',';
      out += formatNumber(g.values[i]);
    }
    finish(out, json_ ? "]}" : "");
  }

  void pose(std::string& out, const char* type, const HandSide* side, const PoseSample& p) const {
    const std::string what = (side ? std::string(type) + "_" + twin::toString(*side) : std::string(type)) +
                             " at t = " + formatNumber(p.t);
    start(out, type, side ? *side : HandSide::kLeft, p.t, what, side != nullptr);
    const double v[7] = {p.p.x(), p.p.y(), p.p.z(), p.q.x(), p.q.y(), p.q.z(), p.q.w()};
    for (int i = 0; i < 7; ++i) {
      checkFinite(v[i], what);
      if (json_) out += i == 0 ? ", \"p\": [" : i == 3 ? "], \"q\": [" : ", ";
      else out += ',';
      out += formatNumber(v[i]);
    }
    finish(out, json_ ? "]}" : "");
  }

  void robotState(std::string& out, const RobotJoints& robot, size_t i) const {
    const RobotJointSample& s = robot.samples[i];
    const std::string what = "robot_state at t = " + formatNumber(s.t);
    if (s.position.size() != robot.names.size())
      throw std::invalid_argument("cannot write " + what + ": " + std::to_string(s.position.size()) +
                                  " positions for " + std::to_string(robot.names.size()) + " joints");
    checkFinite(s.t, what);
    out += json_ ? "{\"type\": \"robot_state\", \"t\": " + formatNumber(s.t) + ", \"position\": ["
                 : formatNumber(s.t) + ",robot_state";
    for (size_t j = 0; j < s.position.size(); ++j) {
      checkFinite(s.position[j], what);
      out += json_ ? (j ? ", " : "") : ",";
      out += formatNumber(s.position[j]);
    }
    out += json_ ? "]}\n" : "\n";
  }

  void keypoints(std::string& out, HandSide side, const KeypointSample& k) const {
    const std::string what = std::string("keypoints_") + twin::toString(side) + " at t = " + formatNumber(k.t);
    start(out, "keypoints", side, k.t, what);
    if (json_) out += ", \"points\": [";
    for (size_t p = 0; p < k.points.size(); ++p) {
      if (json_) out += p ? ", [" : "[";
      for (int c = 0; c < 3; ++c) {
        checkFinite(k.points[p][c], what);
        if (json_) out += c ? ", " : "";
        else out += ',';
        out += formatNumber(k.points[p][c]);
      }
      if (json_) out += ']';
    }
    if (json_) out += ']';
    if (k.confidence != 1) {  // 1, no confidence given, is left out
      if (!(k.confidence >= 0 && k.confidence <= 1))
        throw std::invalid_argument("cannot write " + what + ": confidence is outside [0, 1]");
      out += json_ ? ", \"confidence\": " : ",";
      out += formatNumber(k.confidence);
    }
    finish(out, json_ ? "}" : "");
  }

 private:
  void start(std::string& out, const char* type, HandSide side, double t, const std::string& what,
             bool sided = true) const {
    checkFinite(t, what + ": t");
    if (json_) {
      out += "{\"type\": \"";
      out += type;
      out += '"';
      if (sided) {
        out += ", \"side\": \"";
        out += twin::toString(side);
        out += '"';
      }
      out += ", \"t\": " + formatNumber(t);
    } else {
      out += formatNumber(t) + "," + type;
      if (sided) {
        out += '_';
        out += twin::toString(side);
      }
    }
  }
  static void finish(std::string& out, const char* tail) {
    out += tail;
    out += '\n';
  }

  bool json_;
};

std::vector<std::pair<std::string, std::string>> metaPairs(const LogMetadata& m) {
  std::vector<std::pair<std::string, std::string>> kv = standardMetadata(m);
  for (const auto& [k, v] : m.extra) {
    if (isMetaKey(k) || k == "type" || k == "task")
      throw std::invalid_argument("cannot write metadata: extra key '" + k + "' is a reserved key");
    kv.emplace_back(k, v);
  }
  return kv;
}

void writeHeader(std::string& out, const TeleopLog& log, LogEncoding e) {
  const auto kv = metaPairs(log.meta);
  if (e == LogEncoding::kJsonLines) {
    out += "{\"type\": \"meta\"";
    for (const auto& [k, v] : kv) {
      out += ", " + jsonString(k) + ": ";
      out += k == "synthetic" ? v : jsonString(v);
    }
    out += "}\n";
    if (!log.task.empty()) out += "{\"type\": \"task\", \"text\": " + jsonString(log.task) + "}\n";
    for (const Subtask& s : log.subtasks) {
      checkFinite(s.start, "subtask start");
      checkFinite(s.end, "subtask end");
      out += "{\"type\": \"subtask\", \"start\": " + formatNumber(s.start) + ", \"end\": " + formatNumber(s.end) +
             ", \"text\": " + jsonString(s.text) + "}\n";
    }
    if (!log.robot_state.names.empty()) {
      out += "{\"type\": \"robot_joints\", \"names\": [";
      for (size_t i = 0; i < log.robot_state.names.size(); ++i)
        out += (i ? ", " : "") + jsonString(log.robot_state.names[i]);
      out += "]}\n";
    }
    return;
  }
  auto noNewline = [](const std::string& what, const std::string& v) {
    if (v.find_first_of("\r\n") != std::string::npos)
      throw std::invalid_argument("cannot write " + what + " to CSV: it holds a line break");
  };
  for (const auto& [k, v] : kv) {
    std::string key, value;
    if (!metaComment(k + ":", key, value))
      throw std::invalid_argument("cannot write metadata key '" + k + "' to CSV: keys are letters, digits, _ . -");
    noNewline("metadata '" + k + "'", v);
    out += "# " + k + ":" + (v.empty() ? "" : " " + v) + "\n";
  }
  if (!log.task.empty()) {
    noNewline("the task", log.task);
    out += "# task: " + log.task + "\n";
  }
  for (const Subtask& s : log.subtasks) {
    checkFinite(s.start, "subtask start");
    checkFinite(s.end, "subtask end");
    noNewline("subtask '" + s.text + "'", s.text);
    std::string quoted = "\"";
    for (char c : s.text) quoted += c == '"' ? std::string("\"\"") : std::string(1, c);
    out += formatNumber(s.start) + ",subtask," + formatNumber(s.end) + "," + quoted + "\"\n";
  }
  if (!log.robot_state.names.empty()) {
    out += "0,robot_joints";
    for (const std::string& n : log.robot_state.names) {
      noNewline("robot joint '" + n + "'", n);
      if (n.find_first_of(",\"") != std::string::npos)
        throw std::invalid_argument("cannot write robot joint '" + n + "' to CSV: it holds a comma or a quote");
      out += "," + n;
    }
    out += "\n";
  }
}

}  // namespace

std::string formatLog(const TeleopLog& log, LogEncoding encoding) {
  std::string out;
  writeHeader(out, log, encoding);
  const LineWriter w(encoding);
  // Merge the streams by time; ties go in LogStream order.
  std::array<size_t, kLogStreams> next{};
  auto size = [&](int s) -> size_t {
    switch (static_cast<LogStream>(s)) {
      case LogStream::kGloveLeft: return log.glove[0].size();
      case LogStream::kGloveRight: return log.glove[1].size();
      case LogStream::kControllerLeft: return log.controller[0].size();
      case LogStream::kControllerRight: return log.controller[1].size();
      case LogStream::kHeadset: return log.headset.size();
      case LogStream::kKeypointsLeft: return log.keypoints[0].size();
      case LogStream::kKeypointsRight: return log.keypoints[1].size();
      case LogStream::kRobotState: return log.robot_state.samples.size();
    }
    return 0;
  };
  auto timeOf = [&](int s, size_t i) -> double {
    switch (static_cast<LogStream>(s)) {
      case LogStream::kGloveLeft: return log.glove[0][i].t;
      case LogStream::kGloveRight: return log.glove[1][i].t;
      case LogStream::kControllerLeft: return log.controller[0][i].t;
      case LogStream::kControllerRight: return log.controller[1][i].t;
      case LogStream::kHeadset: return log.headset[i].t;
      case LogStream::kKeypointsLeft: return log.keypoints[0][i].t;
      case LogStream::kKeypointsRight: return log.keypoints[1][i].t;
      case LogStream::kRobotState: return log.robot_state.samples[i].t;
    }
    return 0;
  };
  const HandSide left = HandSide::kLeft, right = HandSide::kRight;
  while (true) {
    int best = -1;
    for (int s = 0; s < kLogStreams; ++s)
      if (next[s] < size(s) && (best < 0 || timeOf(s, next[s]) < timeOf(best, next[best]))) best = s;
    if (best < 0) break;
    const size_t i = next[best]++;
    switch (static_cast<LogStream>(best)) {
      case LogStream::kGloveLeft: w.glove(out, left, log.glove[0][i]); break;
      case LogStream::kGloveRight: w.glove(out, right, log.glove[1][i]); break;
      case LogStream::kControllerLeft: w.pose(out, "controller", &left, log.controller[0][i]); break;
      case LogStream::kControllerRight: w.pose(out, "controller", &right, log.controller[1][i]); break;
      case LogStream::kHeadset: w.pose(out, "headset", nullptr, log.headset[i]); break;
      case LogStream::kKeypointsLeft: w.keypoints(out, left, log.keypoints[0][i]); break;
      case LogStream::kKeypointsRight: w.keypoints(out, right, log.keypoints[1][i]); break;
      case LogStream::kRobotState: w.robotState(out, log.robot_state, i); break;
    }
  }
  return out;
}

void writeLog(const TeleopLog& log, const std::string& path) {
  twin::writeFileAtomically(path, formatLog(log, logEncodingOf(path)));
}

std::vector<std::pair<std::string, std::string>> standardMetadata(const LogMetadata& m) {
  return {
      {"operator", m.operator_name},
      {"robot", m.robot},
      {"hand", m.hand},
      {"source", m.source},
      {"glove_scheme", retarget::toString(m.glove_scheme)},
      {"angle_units", m.angle_units},
      {"length_units", m.length_units},
      {"xr_convention", m.xr_convention},
      {"keypoint_frame", m.keypoint_frame},
      {"synthetic", m.synthetic ? "true" : "false"},
  };
}

}  // namespace egotwin::replay
