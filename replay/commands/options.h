// Typed command options, checked once: each choice an enum with its names
// in one table, each number with its range in one function. The command
// line (replay/cli) and the server's jobs (replay/server/jobs.cc) parse and
// check through these, so both refuse the same values with the same words.
//
// Ports: in  option text (a flag's value, a job's JSON field);
//        out the enum value, or OptionError naming the option (snake_case,
//            e.g. "overlay") and the allowed values or range.
#pragma once

#include <array>
#include <stdexcept>
#include <string>
#include <string_view>
#include <utility>

#include "replay/dataset/dataset_choices.h"
#include "twin/robot_config.h"

namespace egotwin::replay {

// A bad option value; `option` is its snake_case name, which the CLI shows
// as --name (dashes) and the server as options.name.
class OptionError : public std::invalid_argument {
 public:
  OptionError(std::string option, const std::string& what)
      : std::invalid_argument(option + ": " + what), option_(std::move(option)), what_(what) {}
  const std::string& option() const { return option_; }
  const std::string& reason() const { return what_; }

 private:
  std::string option_, what_;
};

enum class Hands { kLeft, kRight, kBoth };  // which hands a command maps
enum class Overlay { kSkeleton, kNone };    // what is drawn over the rendered views

// Per enum, its names in the order --help lists them.
template <typename E>
struct Choices;
template <>
struct Choices<Hands> {
  static constexpr std::array<std::pair<std::string_view, Hands>, 3> table{
      {{"left", Hands::kLeft}, {"right", Hands::kRight}, {"both", Hands::kBoth}}};
};
template <>
struct Choices<Overlay> {
  static constexpr std::array<std::pair<std::string_view, Overlay>, 2> table{
      {{"skeleton", Overlay::kSkeleton}, {"none", Overlay::kNone}}};
};
template <>
struct Choices<DatasetFormat> {
  static constexpr std::array<std::pair<std::string_view, DatasetFormat>, 3> table{
      {{"lerobot", DatasetFormat::kLeRobot}, {"lerobot-v2.1", DatasetFormat::kLeRobotV21}, {"aloha", DatasetFormat::kAloha}}};
};
template <>
struct Choices<EmbodimentChoice> {
  static constexpr std::array<std::pair<std::string_view, EmbodimentChoice>, 3> table{
      {{"robot", EmbodimentChoice::kRobot}, {"human", EmbodimentChoice::kHuman}, {"both", EmbodimentChoice::kBoth}}};
};
// "av1" names the stream's codec, as LeRobot's info.json and ffprobe do.
template <>
struct Choices<VideoCodecChoice> {
  static constexpr std::array<std::pair<std::string_view, VideoCodecChoice>, 3> table{
      {{"auto", VideoCodecChoice::kAuto}, {"av1", VideoCodecChoice::kAv1}, {"h264", VideoCodecChoice::kH264}}};
};
template <>
struct Choices<twin::ModelSource> {
  static constexpr std::array<std::pair<std::string_view, twin::ModelSource>, 2> table{
      {{"embedded", twin::ModelSource::kEmbedded}, {"vendor", twin::ModelSource::kVendor}}};
};

// "left, right, both"
template <typename E>
std::string choiceList() {
  std::string s;
  for (const auto& [name, value] : Choices<E>::table) s += (s.empty() ? "" : ", ") + std::string(name);
  return s;
}

template <typename E>
std::string choiceName(E value) {
  for (const auto& [name, v] : Choices<E>::table)
    if (v == value) return std::string(name);
  return "?";
}

// Throws OptionError naming `option` and the allowed values.
template <typename E>
E parseChoice(const std::string& option, const std::string& text) {
  for (const auto& [name, value] : Choices<E>::table)
    if (text == name) return value;
  throw OptionError(option, "'" + text + "' is not one of " + choiceList<E>());
}

// Range checks shared by the commands; each throws OptionError.
void checkRate(double rate_hz);                 // rate: 0 < rate <= 1000 Hz
void checkFps(double fps, double rate_hz);      // fps: a whole number, 0 < fps <= rate
void checkDuration(double seconds);             // duration: >= 0 s (0: all)
void checkLod(double ratio);                    // lod: 0.01 <= lod <= 1
void checkEvery(int every);                     // every: >= 1
void checkSolverIterations(int iterations);     // solver_iterations: 1..10000

}  // namespace egotwin::replay
