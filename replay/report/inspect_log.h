// What `egotwin inspect-log` says about a recording without writing
// anything: per stream its samples, rate, span, gaps and jumps (as the
// Timeline sees them), the log's metadata and task, what the importer
// assumed (frames, units, conventions, time) and the read's warnings.
//
// Ports: in  a TeleopLog as read or imported, its LogReadReport, the
//            format it was read as ("native", "egodex", ...);
//        out a JSON report and its text rendering.
// Called by `egotwin inspect-log`.
#pragma once

#include <nlohmann/json_fwd.hpp>

#include <string>

#include "replay/log/log_io.h"
#include "replay/log/teleop_log.h"

namespace egotwin::replay {

// {"file", "format", "source", "task", "start_s", "end_s", "duration_s",
//  "streams": {name: {"samples", "first_t", "last_t", "duration_s", "rate_hz",
//  "mean_rate_hz", "gaps": [{"start", "end", "length_s"}], "longest_gap_s",
//  "duplicates", "out_of_order", "jumps"}} (streams with samples only),
//  "subtasks", "metadata": {key: text}, "assumptions": {topic: text},
//  "warnings": [text]}; times in s, rates in Hz.
nlohmann::json inspectLogReport(const TeleopLog& log, const LogReadReport& read, const std::string& format);
std::string inspectLogText(const nlohmann::json& report);

class RosBag;
// A ROS 2 bag's topics, as `inspect-log` lists them beside the streams
// imported from them: [{"name", "type", "messages", "rate_hz" (from the
// receive times), "definition" (the encoding it embeds, or "none")}].
nlohmann::json bagTopicsReport(const RosBag& bag);
// Their text rendering, a line per topic.
std::string bagTopicsText(const nlohmann::json& topics);

}  // namespace egotwin::replay
