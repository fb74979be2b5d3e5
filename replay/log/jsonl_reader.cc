// The JSON Lines reader: one JSON object per line, the meta line first
// (docs/log-format.md).
#include <nlohmann/json.hpp>

#include <algorithm>
#include <cmath>
#include <initializer_list>

#include "replay/log/log_format.h"

namespace egotwin::replay::log_format {

using nlohmann::json;
using twin::HandSide;

namespace {

class JsonLineReader {
 public:
  JsonLineReader(LogReader& r, const json& obj, long line) : r_(r), obj_(obj), line_(line) {}

  // Every key must be one of `allowed`: a misspelt field is an error, not
  // silently a default.
  void allow(std::initializer_list<const char*> allowed, const std::string& type) const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it) {
      if (std::find_if(allowed.begin(), allowed.end(), [&](const char* a) { return it.key() == a; }) !=
          allowed.end())
        continue;
      std::string list;
      for (const char* a : allowed) list += (list.empty() ? "" : ", ") + std::string(a);
      r_.fail(line_, "unknown field '" + it.key() + "' in a " + type + " line (fields: " + list + ")");
    }
  }

  const json& field(const char* name, const std::string& type, const char* expected) const {
    const auto it = obj_.find(name);
    if (it == obj_.end())
      r_.fail(line_, "a " + type + " line needs field '" + name + "' (" + expected + ")");
    return *it;
  }

  std::string text(const char* name, const std::string& type) const {
    const json& j = field(name, type, "text");
    if (!j.is_string()) r_.fail(line_, std::string("'") + name + "' must be text, got " + j.dump());
    return j.get<std::string>();
  }

  double number(const json& j, const std::string& what) const {
    if (!j.is_number())
      r_.fail(line_, what + " is not a finite number (got " + j.dump() + ")" +
                         (j.is_null() ? "; JSON writers turn NaN and infinity into null" : ""));
    const double v = j.get<double>();
    if (!std::isfinite(v)) r_.fail(line_, what + " is not a finite number");
    return v;
  }
  double number(const char* name, const std::string& type, const char* expected) const {
    return number(field(name, type, expected), std::string("'") + name + "'");
  }

  // An array of numbers; `count` < 0 takes any length.
  std::vector<double> numbers(const json& j, const std::string& what, int count) const {
    if (!j.is_array())
      r_.fail(line_, what + " must be an array" +
                         (count >= 0 ? " of " + std::to_string(count) + " numbers" : std::string(" of numbers")) +
                         ", got " + j.dump());
    if (count >= 0 && static_cast<int>(j.size()) != count)
      r_.fail(line_, what + " needs " + std::to_string(count) + " numbers, got " + std::to_string(j.size()));
    std::vector<double> out;
    out.reserve(j.size());
    for (size_t i = 0; i < j.size(); ++i) out.push_back(number(j[i], what + "[" + std::to_string(i) + "]"));
    return out;
  }

  double time(const char* name, const std::string& type) const { return number(name, type, "s"); }

  HandSide side(const std::string& type) const { return parseSide(r_, text("side", type), line_); }

  PoseSample pose(const std::string& type) const {
    PoseSample p;
    p.t = time("t", type);
    const auto pos = numbers(field("p", type, "[x, y, z] m"), "'p'", 3);
    const auto q = numbers(field("q", type, "[x, y, z, w]"), "'q'", 4);
    p.p = Eigen::Vector3d(pos[0], pos[1], pos[2]);
    p.q = r_.unitQuaternion(q[0], q[1], q[2], q[3], line_);
    return p;
  }

  void meta() const {
    for (auto it = obj_.begin(); it != obj_.end(); ++it) {
      const std::string& key = it.key();
      if (key == "type") continue;
      const json& v = it.value();
      if (key == "task") {
        if (!v.is_string()) r_.fail(line_, "meta 'task' must be text, got " + v.dump());
        r_.setTask(v.get<std::string>(), line_);
      } else if (key == "synthetic") {
        if (!v.is_boolean()) r_.fail(line_, "meta 'synthetic' must be true or false, got " + v.dump());
        r_.setMeta(key, v.get<bool>() ? "true" : "false", line_);
      } else if (isMetaKey(key)) {
        if (!v.is_string()) r_.fail(line_, "meta '" + key + "' must be text, got " + v.dump());
        r_.setMeta(key, v.get<std::string>(), line_);
      } else {
        r_.setMeta(key, v.is_string() ? v.get<std::string>() : v.dump(), line_);
      }
    }
  }

  void glove() const {
    allow({"type", "side", "t", "values", "named"}, "glove");
    const HandSide s = side("glove");
    const double t = time("t", "glove");
    const bool has_values = obj_.contains("values"), has_named = obj_.contains("named");
    if (has_values == has_named)
      r_.fail(line_, "a glove line needs exactly one of 'values' (20 numbers, Manus enum order, deg) and "
                     "'named' ({name: deg}, in the meta line's glove_scheme)");
    retarget::GloveValues v{};
    if (has_values) {
      v = gloveOrFail(r_, numbers(obj_["values"], "'values'", -1), line_);
    } else {
      const json& named = obj_["named"];
      if (!named.is_object()) r_.fail(line_, "'named' must be an object {name: deg}, got " + named.dump());
      std::vector<std::pair<std::string, double>> pairs;
      for (auto it = named.begin(); it != named.end(); ++it)
        pairs.emplace_back(it.key(), number(it.value(), "'named." + it.key() + "'"));
      const retarget::ManusScheme scheme = r_.scheme();
      try {
        v = retarget::gloveFromNamed(pairs, &scheme);
      } catch (const retarget::GloveError& e) {
        r_.fail(line_, e.what());
      }
    }
    r_.addGlove(s, t, v, line_);
  }

  void controller() const {
    allow({"type", "side", "t", "p", "q"}, "controller");
    const HandSide s = side("controller");
    r_.addController(s, pose("controller"), line_);
  }

  void headset() const {
    allow({"type", "t", "p", "q"}, "headset");
    r_.addHeadset(pose("headset"), line_);
  }

  void keypoints() const {
    allow({"type", "side", "t", "points", "confidence"}, "keypoints");
    const HandSide s = side("keypoints");
    KeypointSample k;
    k.t = time("t", "keypoints");
    const json& pts = field("points", "keypoints", "21 points [x, y, z], m");
    if (!pts.is_array() || pts.size() != k.points.size())
      r_.fail(line_, "'points' needs 21 points [x, y, z] (wrist, thumb 1-4, index 5-8, middle 9-12, ring 13-16, "
                     "pinky 17-20), got " + (pts.is_array() ? std::to_string(pts.size()) + " entries" : pts.dump()));
    for (size_t i = 0; i < k.points.size(); ++i) {
      const auto xyz = numbers(pts[i], "'points[" + std::to_string(i) + "]'", 3);
      k.points[i] = Eigen::Vector3d(xyz[0], xyz[1], xyz[2]);
    }
    if (obj_.contains("confidence")) k.confidence = r_.confidence(number(obj_["confidence"], "'confidence'"), line_);
    r_.addKeypoints(s, k, line_);
  }

  void robotJoints() const {
    allow({"type", "names"}, "robot_joints");
    const json& names = field("names", "robot_joints", "the robot's joint names");
    if (!names.is_array()) r_.fail(line_, "'names' must be a list of joint names, got " + names.dump());
    std::vector<std::string> out;
    for (const json& n : names) {
      if (!n.is_string()) r_.fail(line_, "'names' must hold text only, got " + n.dump());
      out.push_back(n.get<std::string>());
    }
    r_.setRobotJoints(std::move(out), line_);
  }

  void robotState() const {
    allow({"type", "t", "position"}, "robot_state");
    RobotJointSample s;
    s.t = time("t", "robot_state");
    s.position = numbers(field("position", "robot_state", "one position per robot joint, rad or m"), "'position'", -1);
    r_.addRobotState(std::move(s), line_);
  }

  void subtask() const {
    allow({"type", "start", "end", "text"}, "subtask");
    const double start = time("start", "subtask"), end = time("end", "subtask");
    r_.addSubtask(start, end, text("text", "subtask"), line_);
  }

  void task() const {
    allow({"type", "text"}, "task");
    r_.setTask(text("text", "task"), line_);
  }

 private:
  LogReader& r_;
  const json& obj_;
  long line_;
};

}  // namespace

TeleopLog parseJsonLines(std::string_view text, const std::string& name, LogReadReport* report) {
  LogReader r(name, report);
  bool meta_seen = false;
  forEachLine(r, text, [&](std::string_view l, long line) {
    if (trim(l).empty()) return;
    json obj;
    try {
      obj = json::parse(l);
    } catch (const json::out_of_range& e) {
      r.fail(line, std::string("a number out of range, not a finite double (") + e.what() + ")");
    } catch (const json::exception& e) {
      const std::string s(l);
      const bool non_finite = s.find("NaN") != std::string::npos || s.find("Infinity") != std::string::npos ||
                              s.find("nan") != std::string::npos || s.find("inf") != std::string::npos;
      r.fail(line, std::string("malformed JSON: expected one JSON object per line (") + e.what() + ")" +
                       (non_finite ? "; JSON has no NaN or Infinity, and non-finite numbers are not valid samples"
                                   : ""));
    }
    if (!obj.is_object()) r.fail(line, "expected a JSON object {\"type\": ...}, got " + obj.dump());
    const auto type_it = obj.find("type");
    if (type_it == obj.end() || !type_it->is_string())
      r.fail(line, "a line needs a \"type\" (meta, task, glove, controller, headset, keypoints, subtask)");
    const std::string type = type_it->get<std::string>();
    JsonLineReader j(r, obj, line);
    if (!meta_seen) {
      if (type != "meta")
        r.fail(line, "expected the meta line first ({\"type\": \"meta\", \"glove_scheme\": ..., ...}), got a " +
                         type + " line");
      meta_seen = true;
      j.meta();
      return;
    }
    if (type == "glove") j.glove();
    else if (type == "controller") j.controller();
    else if (type == "headset") j.headset();
    else if (type == "keypoints") j.keypoints();
    else if (type == "subtask") j.subtask();
    else if (type == "task") j.task();
    else if (type == "robot_joints") j.robotJoints();
    else if (type == "robot_state") j.robotState();
    else if (type == "meta") r.fail(line, "a second meta line: a log has one, the first line");
    else
      r.fail(line, "unknown type '" + type +
                       "' (valid: meta, task, glove, controller, headset, keypoints, subtask, robot_joints, "
                       "robot_state)");
  });
  if (!meta_seen) r.fail(0, "no meta line: expected {\"type\": \"meta\", ...} as the first line");
  return r.finish();
}

}  // namespace egotwin::replay::log_format
