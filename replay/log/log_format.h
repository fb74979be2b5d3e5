// Private to replay/log/: what the native log readers (JSON Lines, CSV) and
// the writer share: the metadata keys, number and text helpers, and
// LogReader, the state of one read (the log being filled, where each sample
// came from, the counted oddities). Included by log_io.cc, log_reader.cc,
// jsonl_reader.cc, csv_reader.cc and log_writer.cc only.
#pragma once

#include <array>
#include <cstddef>
#include <set>
#include <string>
#include <string_view>
#include <utility>
#include <vector>

#include "replay/log/log_io.h"

namespace egotwin::replay::log_format {

// deg: a glove value beyond this is a glitch (../shared/FACTS.md).
constexpr double kGlitchDeg = 180.0;

extern const char* const kStreamNames[kLogStreams];

// The metadata keys with a field of their own in LogMetadata.
bool isMetaKey(const std::string& key);
// Without leading and trailing blanks (spaces, tabs).
std::string trim(std::string_view s);
// The shortest text that reads back to the same double ("-0.0" for -0).
std::string formatNumber(double v);
inline int streamIndex(LogStream s) { return static_cast<int>(s); }
// "# key: value" at the top of a CSV (the text after '#', trimmed): key is
// [A-Za-z0-9_.-]+. False when `body` is not one.
bool metaComment(std::string_view body, std::string& key, std::string& value);

// One read: the log being filled, where each sample came from, the report.
class LogReader {
 public:
  LogReader(std::string name, LogReadReport* report) : name_(std::move(name)), report_(report) {
    log_.file = name_;
  }

  [[noreturn]] void fail(long line, const std::string& what) const { throw LogError(name_, line, what); }

  // The naming the meta line declared, for glove values given by name.
  retarget::ManusScheme scheme() const { return log_.meta.glove_scheme; }

  // -- metadata, given as text (CSV) or already converted from JSON.
  void setMeta(const std::string& key, const std::string& value, long line);
  void setTask(const std::string& text, long line);

  // -- samples, already checked for shape and finiteness.
  void addGlove(twin::HandSide side, double t, const retarget::GloveValues& v, long line);
  void addController(twin::HandSide side, const PoseSample& p, long line);
  void addHeadset(const PoseSample& p, long line);
  void addKeypoints(twin::HandSide side, const KeypointSample& k, long line);
  void addSubtask(double start, double end, std::string text, long line);
  // The robot's joints: named once, before their first sample.
  void setRobotJoints(std::vector<std::string> names, long line);
  void addRobotState(RobotJointSample sample, long line);

  double confidence(double c, long line) const;

  // |‖q‖ - 1| within 1e-3 is normalised, beyond it refused.
  Eigen::Quaterniond unitQuaternion(double x, double y, double z, double w, long line);

  // Sorts and checks every stream, fills the report; the reader is spent.
  TeleopLog finish();

 private:
  StreamReadCounts& counts(LogStream s) { return found_.of(s); }
  // Renormalisations are counted against the stream of the sample that follows.
  void chargeRenormalised(LogStream s);
  void noteSample(LogStream s, long line);
  void warn(long line, LogStream s, const std::string& what);
  template <class Sample>
  void finishStream(std::vector<Sample>& samples, LogStream s);
  void checkRadians(const std::vector<GloveSample>& samples, LogStream s);

  LogReadReport found_;
  std::string name_;
  LogReadReport* report_;
  TeleopLog log_;
  std::set<std::string> meta_seen_;
  bool task_seen_ = false;
  long robot_joints_line_ = 0;
  std::array<std::vector<long>, kLogStreams> lines_;
  std::array<std::pair<long, std::string>, 2> first_glitch_;
  std::size_t pending_renormalised_ = 0;
};

twin::HandSide parseSide(const LogReader& r, const std::string& text, long line);
retarget::GloveValues gloveOrFail(const LogReader& r, const std::vector<double>& values, long line);

// Splits text into lines (without '\n', a trailing '\r' dropped); a last
// line that is not ended by '\n' and holds more than blanks is a truncated
// file, never a record.
template <class OnLine>
void forEachLine(const LogReader& r, std::string_view text, OnLine on_line) {
  long line = 0;
  size_t pos = 0;
  while (pos < text.size()) {
    ++line;
    const size_t nl = text.find('\n', pos);
    std::string_view l = text.substr(pos, nl == std::string_view::npos ? std::string_view::npos : nl - pos);
    if (nl == std::string_view::npos) {
      if (!trim(l).empty())
        r.fail(line, "truncated last line: the file ends mid-line, without a newline (a recording cut off "
                     "while writing?); every line, the last included, must end with a newline");
      return;
    }
    if (!l.empty() && l.back() == '\r') l.remove_suffix(1);
    on_line(l, line);
    pos = nl + 1;
  }
}

// The two readers (jsonl_reader.cc, csv_reader.cc); `name` stands for the file.
TeleopLog parseJsonLines(std::string_view text, const std::string& name, LogReadReport* report);
TeleopLog parseCsv(std::string_view text, const std::string& name, LogReadReport* report);

}  // namespace egotwin::replay::log_format
