// The native teleop log: one file, JSON Lines (.jsonl) or CSV (.csv), both
// meant to be written by hand as well as by a recorder (docs/log-format.md).
//
// Ports: in  a .jsonl or .csv file (or its text);
//        out TeleopLog (streams sorted by time, quaternions unit) plus a
//            LogReadReport of counted, non-fatal oddities per stream;
//        and back: TeleopLog -> file, numbers that round-trip exactly.
// Called by the CLI, the replay engine and the tests; the Timeline
// (replay/log/timeline.h) takes the TeleopLog from here.
#pragma once

#include <array>
#include <cstddef>
#include <string>
#include <string_view>
#include <vector>

#include "replay/log/teleop_log.h"

namespace egotwin::replay {

// The sample streams of a log, named as in the CSV's second column.
enum class LogStream {
  kGloveLeft,
  kGloveRight,
  kControllerLeft,
  kControllerRight,
  kHeadset,
  kKeypointsLeft,
  kKeypointsRight,
  kRobotState,
};
inline constexpr int kLogStreams = 8;
// "glove_left", "glove_right", "controller_left", "controller_right",
// "headset", "keypoints_left", "keypoints_right", "robot_state".
const char* toString(LogStream stream);
// The per-side streams of a side.
LogStream gloveStream(twin::HandSide side);
LogStream controllerStream(twin::HandSide side);
LogStream keypointsStream(twin::HandSide side);

enum class LogEncoding { kJsonLines, kCsv };
// By the path's extension, .jsonl or .csv; anything else is a LogError
// naming the two.
LogEncoding logEncodingOf(const std::string& path);

// Counted per stream while reading; none of these stops the read.
struct StreamReadCounts {
  std::size_t samples = 0;
  std::size_t out_of_order = 0;  // samples earlier than the one before them in the file (then sorted, stably)
  std::size_t repeated_t = 0;    // samples whose t equals the previous sample's (after sorting; kept)
  std::size_t glitches = 0;      // glove samples with a value beyond +-180 deg (kept as read)
  std::size_t renormalised = 0;  // quaternions off unit norm by 1e-12..1e-3, normalised
  bool looks_like_radians = false;  // glove: every |value| < pi deg over more than 1 s of samples
};

// What a read found that is worth a look but not an error. `warnings` holds
// one line per stream and kind ("file:line: glove_left: ..."; the line is the
// first occurrence); quaternion renormalisation is counted but not warned.
struct LogReadReport {
  std::array<StreamReadCounts, kLogStreams> streams{};
  std::vector<std::string> warnings;

  const StreamReadCounts& of(LogStream s) const { return streams[static_cast<int>(s)]; }
  StreamReadCounts& of(LogStream s) { return streams[static_cast<int>(s)]; }
};

// Reads a log by its extension. Throws LogError (file:line: what was
// expected) for anything that cannot be read as given; fills `report` (when
// given) with the counted warnings. The returned log's `file` is `path`.
TeleopLog readLog(const std::string& path, LogReadReport* report = nullptr);
// The same from text already in memory; `name` stands for the file in errors.
TeleopLog parseLog(std::string_view text, LogEncoding encoding, const std::string& name,
                   LogReadReport* report = nullptr);

// Writes a log by its extension, atomically (twin/atomic_file.h). Samples
// of all streams are merged by time (ties in LogStream order), subtasks come
// first; numbers are the shortest text that reads back to the same double.
// Throws std::invalid_argument for a log that could not be read back as
// written (a non-finite number, a newline in a CSV metadata value, ...).
void writeLog(const TeleopLog& log, const std::string& path);
std::string formatLog(const TeleopLog& log, LogEncoding encoding);

}  // namespace egotwin::replay
