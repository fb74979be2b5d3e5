// The CSV reader: "# key: value" metadata comments at the top, then one
// row per sample, `t,stream,values...` (docs/log-format.md).
#include <charconv>
#include <cmath>

#include "replay/log/log_format.h"

namespace egotwin::replay::log_format {

using twin::HandSide;

namespace {

// Splits a CSV row; a field may be double-quoted, with "" for a quote.
std::vector<std::string> splitCsv(const LogReader& r, std::string_view row, long line) {
  std::vector<std::string> fields;
  size_t i = 0;
  while (true) {
    while (i < row.size() && (row[i] == ' ' || row[i] == '\t')) ++i;
    std::string f;
    if (i < row.size() && row[i] == '"') {
      ++i;
      while (true) {
        if (i >= row.size()) r.fail(line, "a quoted field has no closing quote");
        if (row[i] == '"') {
          if (i + 1 < row.size() && row[i + 1] == '"') {
            f += '"';
            i += 2;
            continue;
          }
          ++i;
          break;
        }
        f += row[i++];
      }
      while (i < row.size() && (row[i] == ' ' || row[i] == '\t')) ++i;
      if (i < row.size() && row[i] != ',') r.fail(line, "text after a quoted field's closing quote");
    } else {
      const size_t comma = row.find(',', i);
      f = trim(row.substr(i, comma == std::string_view::npos ? std::string_view::npos : comma - i));
      i = comma == std::string_view::npos ? row.size() : comma;
    }
    fields.push_back(std::move(f));
    if (i >= row.size()) break;
    ++i;  // the comma
  }
  return fields;
}

double csvNumber(const LogReader& r, const std::string& field, const std::string& what, long line) {
  if (field.empty()) r.fail(line, what + " is empty: expected a finite number");
  const char* b = field.data();
  const char* e = b + field.size();
  if (*b == '+') ++b;
  double v = 0;
  const auto res = std::from_chars(b, e, v);
  if (res.ec != std::errc() || res.ptr != e)
    r.fail(line, what + " '" + field + "' is not a finite number");
  if (!std::isfinite(v)) r.fail(line, what + " '" + field + "' is not a finite number");
  return v;
}

}  // namespace

TeleopLog parseCsv(std::string_view text, const std::string& name, LogReadReport* report) {
  LogReader r(name, report);
  bool header = true;  // before the first data row: comments may be metadata
  forEachLine(r, text, [&](std::string_view l, long line) {
    const std::string row = trim(l);
    if (row.empty()) return;
    if (row[0] == '#') {
      std::string key, value;
      if (header && metaComment(trim(std::string_view(row).substr(1)), key, value)) {
        if (key == "task") r.setTask(value, line);
        else r.setMeta(key, value, line);
      }
      return;
    }
    const std::vector<std::string> f = splitCsv(r, row, line);
    if (header && !f.empty() && f[0] == "t") return;  // an optional column header
    header = false;
    if (f.size() < 2)
      r.fail(line, "a row needs t and a stream (glove_left, controller_right, headset, keypoints_left, subtask, "
                   "...), got one field");
    const std::string& stream = f[1];
    const size_t values = f.size() - 2;
    auto need = [&](size_t n, const char* what) {
      if (values != n)
        r.fail(line, "a " + stream + " row needs t, " + stream + " and " + what + ", got " +
                         std::to_string(values) + " value(s)");
    };
    auto num = [&](size_t i, const std::string& what) { return csvNumber(r, f[i], what, line); };
    if (stream == "subtask") {
      if (values != 2) r.fail(line, "a subtask row is start,subtask,end,text (text quoted if it has commas), got " +
                                        std::to_string(f.size()) + " fields");
      r.addSubtask(num(0, "subtask start"), num(2, "subtask end"), f[3], line);
      return;
    }
    if (stream == "robot_joints") {
      if (values == 0) r.fail(line, "a robot_joints row is 0,robot_joints,name,name,...: it names no joint");
      r.setRobotJoints(std::vector<std::string>(f.begin() + 2, f.end()), line);
      return;
    }
    const double t = num(0, "t");
    if (stream == "robot_state") {
      RobotJointSample s;
      s.t = t;
      for (size_t i = 2; i < f.size(); ++i) s.position.push_back(num(i, "robot position " + std::to_string(i - 2)));
      r.addRobotState(std::move(s), line);
      return;
    }
    const size_t us = stream.find('_');
    const std::string kind = us == std::string::npos ? stream : stream.substr(0, us);
    const bool sided = kind == "glove" || kind == "controller" || kind == "keypoints";
    if (stream == "headset" || (sided && us != std::string::npos)) {
      HandSide side = HandSide::kLeft;
      if (sided) side = parseSide(r, stream.substr(us + 1), line);
      if (kind == "glove") {
        std::vector<double> v;
        for (size_t i = 2; i < f.size(); ++i) v.push_back(num(i, "glove value " + std::to_string(i - 2)));
        r.addGlove(side, t, gloveOrFail(r, v, line), line);
      } else if (kind == "keypoints") {
        if (values != 63 && values != 64) need(63, "63 numbers (21 points x, y, z, m), then an optional confidence");
        KeypointSample k;
        k.t = t;
        for (size_t p = 0; p < k.points.size(); ++p)
          for (int c = 0; c < 3; ++c)
            k.points[p][c] = num(2 + 3 * p + c, "point " + std::to_string(p) + " " + "xyz"[c]);
        if (values == 64) k.confidence = r.confidence(num(65, "confidence"), line);
        r.addKeypoints(side, k, line);
      } else {
        need(7, "7 numbers (x, y, z in m, then qx, qy, qz, qw)");
        PoseSample p;
        p.t = t;
        p.p = Eigen::Vector3d(num(2, "x"), num(3, "y"), num(4, "z"));
        p.q = r.unitQuaternion(num(5, "qx"), num(6, "qy"), num(7, "qz"), num(8, "qw"), line);
        if (kind == "headset") r.addHeadset(p, line);
        else r.addController(side, p, line);
      }
      return;
    }
    r.fail(line, "unknown stream '" + stream +
                     "' (valid: glove_left, glove_right, controller_left, controller_right, headset, "
                     "keypoints_left, keypoints_right, subtask, robot_joints, robot_state)");
  });
  return r.finish();
}

}  // namespace egotwin::replay::log_format
