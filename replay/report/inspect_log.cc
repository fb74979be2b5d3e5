#include "replay/report/inspect_log.h"

#include <nlohmann/json.hpp>

#include <algorithm>
#include <cstdio>

#include "replay/log/importers.h"
#include "replay/log/rosbag.h"
#include "replay/log/timeline.h"

namespace egotwin::replay {

using nlohmann::json;

namespace {

// The standard keys as the native formats name them, then every other one
// but the stated assumptions (reported on their own).
json metadataOf(const LogMetadata& m) {
  json j = json::object();
  for (const auto& [k, v] : standardMetadata(m)) j[k] = v;
  for (const auto& [k, v] : m.extra)
    if (k.rfind(kAssumedPrefix, 0) != 0) j[k] = v;
  return j;
}

json streamOf(const StreamReport& r) {
  json gaps = json::array();
  double longest = 0;
  for (const TimeGap& g : r.gaps) {
    gaps.push_back({{"start", g.start}, {"end", g.end}, {"length_s", g.end - g.start}});
    longest = std::max(longest, g.end - g.start);
  }
  return {{"samples", r.samples},
          {"first_t", r.first_t},
          {"last_t", r.last_t},
          {"duration_s", r.last_t - r.first_t},
          {"rate_hz", r.rate_hz},
          {"mean_rate_hz", r.mean_rate_hz},
          {"gaps", gaps},
          {"longest_gap_s", longest},
          {"duplicates", r.duplicates},
          {"out_of_order", r.out_of_order},
          {"jumps", r.jumps.size()}};
}

}  // namespace

json inspectLogReport(const TeleopLog& log, const LogReadReport& read, const std::string& format) {
  const Timeline timeline(log);
  json streams = json::object();
  for (const StreamReport& r : timeline.reports()) {
    if (!r.present) continue;
    json s = streamOf(r);
    // The file's own order, before the Timeline's copy was sorted.
    s["out_of_order"] = std::max(r.out_of_order, read.of(r.stream).out_of_order);
    streams[toString(r.stream)] = std::move(s);
  }
  json assumptions = json::object();
  for (const auto& [topic, text] : statedAssumptions(log.meta)) assumptions[topic] = text;
  const bool any = timeline.frameCount() > 0;
  return {{"file", log.file},
          {"format", format},
          {"source", log.meta.source},
          {"task", log.task},
          {"start_s", any ? timeline.startTime() : 0.0},
          {"end_s", any ? timeline.endTime() : 0.0},
          {"duration_s", any ? timeline.endTime() - timeline.startTime() : 0.0},
          {"streams", streams},
          {"subtasks", log.subtasks.size()},
          {"metadata", metadataOf(log.meta)},
          {"assumptions", assumptions},
          {"warnings", read.warnings}};
}

json bagTopicsReport(const RosBag& bag) {
  json topics = json::array();
  for (const BagTopic& t : bag.topics()) {
    const double span = static_cast<double>(t.last_ns - t.first_ns) * 1e-9;
    topics.push_back({{"name", t.name},
                      {"type", t.type},
                      {"messages", t.messages},
                      {"rate_hz", t.messages > 1 && span > 0 ? static_cast<double>(t.messages - 1) / span : 0.0},
                      {"definition", t.definition_encoding.empty() ? "none" : t.definition_encoding}});
  }
  return topics;
}

std::string bagTopicsText(const json& topics) {
  std::string out = "  bag topic                            type                                  messages    rate Hz\n";
  char line[512];
  for (const json& t : topics) {
    std::snprintf(line, sizeof line, "  %-36s %-36s %9zu %10.3f\n", t["name"].get<std::string>().c_str(),
                  t["type"].get<std::string>().c_str(), t["messages"].get<std::size_t>(), t["rate_hz"].get<double>());
    out += line;
  }
  return out;
}

std::string inspectLogText(const json& r) {
  std::string out;
  char line[256];
  std::snprintf(line, sizeof line, "log %s (%s): %.3f s, %zu subtask(s)\n", r["file"].get<std::string>().c_str(),
                r["format"].get<std::string>().c_str(), r["duration_s"].get<double>(),
                r["subtasks"].get<std::size_t>());
  out += line;
  if (!r["task"].get<std::string>().empty()) out += "  task: " + r["task"].get<std::string>() + "\n";
  if (r["streams"].empty()) out += "  no samples\n";
  else out += "  stream              samples     rate Hz   span s            gaps  longest gap s  jumps\n";
  for (const auto& [name, s] : r["streams"].items()) {
    std::snprintf(line, sizeof line, "  %-18s %8zu %11.3f   %7.3f-%-8.3f %5zu %14.3f %6zu\n", name.c_str(),
                  s["samples"].get<std::size_t>(), s["rate_hz"].get<double>(), s["first_t"].get<double>(),
                  s["last_t"].get<double>(), s["gaps"].size(), s["longest_gap_s"].get<double>(),
                  s["jumps"].get<std::size_t>());
    out += line;
  }
  for (const auto& [topic, text] : r["assumptions"].items())
    out += "  assumed " + topic + ": " + text.get<std::string>() + "\n";
  for (const auto& [k, v] : r["metadata"].items())
    if (!v.get<std::string>().empty()) out += "  " + k + ": " + v.get<std::string>() + "\n";
  for (const auto& w : r["warnings"]) out += "  warning: " + w.get<std::string>() + "\n";
  if (r.contains("bag_topics")) out += bagTopicsText(r["bag_topics"]);
  return out;
}

}  // namespace egotwin::replay
