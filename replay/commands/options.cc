#include "replay/commands/options.h"

#include <cmath>
#include <cstdio>

namespace egotwin::replay {

namespace {

std::string number(double v) {
  char b[32];
  std::snprintf(b, sizeof b, "%g", v);
  return b;
}

}  // namespace

void checkRate(double rate_hz) {
  if (!(rate_hz > 0 && rate_hz <= 1000))
    throw OptionError("rate", "expected 0 < rate <= 1000 (Hz), got " + number(rate_hz));
}

void checkFps(double fps, double rate_hz) {
  if (!(fps > 0 && fps <= rate_hz))
    throw OptionError("fps", "expected 0 < fps <= the replay rate (" + number(rate_hz) + " Hz), got " + number(fps));
  // LeRobot's info.json types fps as an int (v0.6.1, src/lerobot/datasets/utils.py DatasetInfo.fps).
  if (fps != std::round(fps)) throw OptionError("fps", "expected a whole number of frames per second, got " + number(fps));
}

void checkDuration(double seconds) {
  if (!(seconds >= 0 && std::isfinite(seconds)))
    throw OptionError("duration", "expected a duration >= 0 (s; 0: the whole log), got " + number(seconds));
}

void checkLod(double ratio) {
  if (!(ratio >= 0.01 && ratio <= 1))
    throw OptionError("lod", "expected 0.01 <= lod <= 1 (the fraction of triangles kept), got " + number(ratio));
}

void checkEvery(int every) {
  if (every < 1) throw OptionError("every", "expected a positive integer (frames), got " + std::to_string(every));
}

void checkSolverIterations(int iterations) {
  if (iterations < 1 || iterations > 10000)
    throw OptionError("solver_iterations", "expected 1 <= solver_iterations <= 10000, got " + std::to_string(iterations));
}

}  // namespace egotwin::replay
