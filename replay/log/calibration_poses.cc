#include "replay/log/calibration_poses.h"

#include <algorithm>
#include <stdexcept>

#include "replay/log/synthetic_script.h"
#include "twin/human_hand.h"

namespace egotwin::replay {

namespace {

constexpr const char* kPrefix = "calibrate: ";

std::string poseOfLabel(const std::string& label) {
  const std::string name = label.rfind(kPrefix, 0) == 0 ? label.substr(std::char_traits<char>::length(kPrefix)) : label;
  const auto& names = calibrationPoseNames();
  return std::find(names.begin(), names.end(), name) != names.end() ? name : std::string();
}

}  // namespace

const std::vector<std::string>& calibrationPoseNames() {
  static const std::vector<std::string> names = {"open hand",
                                                 "fist",
                                                 "pinch thumb to index",
                                                 "pinch thumb to middle",
                                                 "pinch thumb to ring",
                                                 "pinch thumb to little",
                                                 "spread fingers"};
  return names;
}

retarget::GloveValues knownReadings(const std::string& pose, twin::HandSide side) {
  namespace syn = synthetic;
  const auto& names = calibrationPoseNames();
  const auto at = std::find(names.begin(), names.end(), pose);
  if (at == names.end()) {
    std::string valid;
    for (const auto& n : names) valid += (valid.empty() ? "" : ", ") + n;
    throw std::invalid_argument("calibration pose '" + pose + "' is not one of: " + valid);
  }
  const int k = int(at - names.begin());
  twin::HandAngles a;
  if (k == 0) a = syn::openHand();
  else if (k == 1) a = syn::fistHand();
  else if (k == 6) a = syn::spreadHand();
  else a = syn::pinchHand(twin::standardHumanHand(), k - 2);
  return twin::anatomicalToManus(a, side);
}

PoseSegment parsePoseSegment(const std::string& text) {
  const std::size_t eq = text.rfind('='), colon = text.rfind(':');
  if (eq == std::string::npos || colon == std::string::npos || colon < eq)
    throw std::invalid_argument("'" + text + "': expected NAME=T0:T1 (seconds), e.g. 'fist=3.2:4.0'");
  PoseSegment s;
  s.pose = text.substr(0, eq);
  try {
    std::size_t used = 0;
    const std::string a = text.substr(eq + 1, colon - eq - 1), b = text.substr(colon + 1);
    s.start = std::stod(a, &used);
    if (used != a.size()) throw std::invalid_argument(a);
    s.end = std::stod(b, &used);
    if (used != b.size()) throw std::invalid_argument(b);
  } catch (const std::exception&) {
    throw std::invalid_argument("'" + text + "': T0 and T1 must be numbers of seconds");
  }
  if (!(s.end > s.start)) throw std::invalid_argument("'" + text + "': T1 must be after T0");
  knownReadings(s.pose, twin::HandSide::kLeft);  // the name is checked here
  return s;
}

std::vector<PoseSegment> calibrationSegments(const TeleopLog& log, const std::vector<PoseSegment>& given) {
  if (!given.empty()) return given;
  std::vector<PoseSegment> out;
  for (const auto& s : log.subtasks) {
    const std::string pose = poseOfLabel(s.text);
    if (!pose.empty()) out.push_back({pose, s.start, s.end});
  }
  return out;
}

std::vector<retarget::CalibrationPose> calibrationPosesOf(const TeleopLog& log, twin::HandSide side,
                                                          const std::vector<PoseSegment>& segments) {
  std::vector<retarget::CalibrationPose> poses;
  const auto& glove = log.glove[TeleopLog::index(side)];
  for (const auto& seg : segments) {
    const double hold = seg.end - (seg.end - seg.start) / 2.0;
    std::vector<const GloveSample*> in;
    for (const auto& g : glove)
      if (g.t >= hold && g.t <= seg.end) in.push_back(&g);
    if (in.size() < 3) continue;
    retarget::CalibrationPose p;
    p.name = seg.pose;
    p.known = knownReadings(seg.pose, side);
    std::vector<double> v(in.size());
    const std::size_t trim = in.size() / 10;  // a tenth off each end: glitches go, little noise stays
    for (int i = 0; i < 20; ++i) {
      for (std::size_t k = 0; k < in.size(); ++k) v[k] = in[k]->values[i];
      std::sort(v.begin(), v.end());
      double sum = 0;
      for (std::size_t k = trim; k < v.size() - trim; ++k) sum += v[k];
      p.measured[i] = sum / double(v.size() - 2 * trim);
    }
    poses.push_back(p);
  }
  return poses;
}

void applyOperatorCalibration(TeleopLog& log, const retarget::OperatorCalibration& calibration) {
  for (int s = 0; s < 2; ++s) {
    if (!calibration.hands[s]) continue;
    for (auto& g : log.glove[s]) g.values = calibration.hands[s]->correct(g.values);
  }
}

}  // namespace egotwin::replay
