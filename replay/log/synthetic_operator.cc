#include "replay/log/synthetic_operator.h"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "replay/log/assets.h"
#include "replay/log/synthetic_script.h"
#include "retarget/wrist_pose.h"
#include "retarget/xr_frames.h"

namespace egotwin::replay {

using synthetic::HandTarget;
using synthetic::humanWristInHand;
using synthetic::isometry;
using synthetic::kControllerStream;
using synthetic::kDeg;
using synthetic::kGloveStream;
using synthetic::kHeadsetStream;
using synthetic::kKeypointStream;
using synthetic::kMicroseconds;
using synthetic::kPi;
using synthetic::kSides;
using synthetic::kSwayStream;
using synthetic::layoutInHead;
using synthetic::makeTask;
using synthetic::quantize;
using synthetic::Random;
using synthetic::Task;
using twin::HandSide;

namespace {

// ---------------------------------------------------------------------------
// Sampling.

// A slow sway of a held hand: per axis two sines, ~1 mm each, 0.2-0.8 Hz.
struct Sway {
  struct Wave {
    double amplitude, frequency, phase;  // m or rad, Hz, rad
  };
  std::array<std::array<Wave, 2>, 6> axes;  // x, y, z (m), then rotation about x, y, z (rad)
  explicit Sway(Random& rng) {
    for (int a = 0; a < 6; ++a)
      for (Wave& w : axes[a]) w = {a < 3 ? 0.001 : 0.004, rng.uniform(0.2, 0.8), rng.uniform(0, 2 * kPi)};
  }
  Eigen::Matrix<double, 6, 1> at(double t) const {
    Eigen::Matrix<double, 6, 1> v;
    for (int a = 0; a < 6; ++a) {
      v[a] = 0;
      for (const Wave& w : axes[a]) v[a] += w.amplitude * std::sin(2 * kPi * w.frequency * t + w.phase);
    }
    return v;
  }
};

// Sample times of one stream: i / rate, jittered by up to `jitter` s (kept
// increasing: jitter < half a period), with bursts of 5-15 samples dropped
// (gaps of 60-160 ms at 100 Hz, which a Timeline reports as gaps)
// so that `dropout` of them go missing on average.
std::vector<double> sampleTimes(Random& rng, double duration, double rate, double jitter, double dropout) {
  const long n = static_cast<long>(std::floor(duration * rate + 1e-9)) + 1;
  constexpr int kMinBurst = 5, kMaxBurst = 15;
  const double mean_burst = 0.5 * (kMinBurst + kMaxBurst);
  // A burst starts at a kept sample with probability p: kept runs average
  // 1/p samples, dropped runs mean_burst, so the dropped fraction is
  // p mean_burst / (1 + p mean_burst) = dropout.
  const double p = dropout > 0 ? dropout / ((1 - dropout) * mean_burst) : 0;
  std::vector<double> t;
  t.reserve(static_cast<size_t>(n));
  int skip = 0;
  bool after_burst = false;  // the sample after a burst is kept: bursts never merge
  for (long i = 0; i < n; ++i) {
    const double jit = jitter > 0 ? rng.uniform(-jitter, jitter) : 0;
    const bool start_burst = p > 0 && rng.uniform() < p;
    if (skip > 0) {
      after_burst = --skip == 0;
      continue;
    }
    if (start_burst && i > 0 && !after_burst) {
      skip = rng.integer(kMinBurst, kMaxBurst) - 1;
      continue;
    }
    after_burst = false;
    t.push_back(std::min(quantize(std::max(i / rate + jit, 0.0), kMicroseconds), duration));
  }
  return t;
}

// The sensors' resolution: values are written on these grids (well below
// the noise), so a log's numbers print short. Quaternions stay exact (unit).
constexpr double kGloveResolution = 1e3;     // per deg: 0.001 deg
constexpr double kPositionResolution = 1e5;  // per m: 0.01 mm
Eigen::Vector3d quantizePosition(const Eigen::Vector3d& p) {
  return {quantize(p.x(), kPositionResolution), quantize(p.y(), kPositionResolution),
          quantize(p.z(), kPositionResolution)};
}

Eigen::Quaterniond perturbed(const Eigen::Quaterniond& q, const Eigen::Vector3d& rotation_vector) {
  const double angle = rotation_vector.norm();
  if (angle == 0) return q;
  return (q * Eigen::Quaterniond(Eigen::AngleAxisd(angle, rotation_vector / angle))).normalized();
}

void checkOptions(const SynthOptions& o) {
  auto bad = [](const std::string& what) { throw std::invalid_argument("synthesizeLog: " + what); };
  if (!(o.rate_hz > 0) || !std::isfinite(o.rate_hz)) bad("rate_hz must be positive, got " + std::to_string(o.rate_hz));
  if (!(o.duration_s >= 0) || !std::isfinite(o.duration_s))
    bad("duration_s must be 0 (natural length) or positive, got " + std::to_string(o.duration_s));
  if (!(o.glove_noise_deg >= 0) || !(o.position_noise_m >= 0) || !(o.orientation_noise_rad >= 0) || !(o.jitter_s >= 0))
    bad("noise levels and jitter_s must be finite and non-negative");
  if (!(o.dropout_rate >= 0 && o.dropout_rate <= 0.5))
    bad("dropout_rate must lie in [0, 0.5], got " + std::to_string(o.dropout_rate));
  if (!(o.bias_gain >= 0 && o.bias_gain <= 0.5) || !(o.bias_offset_deg >= 0 && o.bias_offset_deg <= 30))
    bad("bias_gain must lie in [0, 0.5] and bias_offset_deg in [0, 30] deg");
}

}  // namespace

const char* toString(SynthScenario scenario) {
  switch (scenario) {
    case SynthScenario::kHandExercise: return "hand-exercise";
    case SynthScenario::kTomatoSorting: return "tomato-sorting";
    case SynthScenario::kBoxing: return "boxing";
    case SynthScenario::kPackaging: return "packaging";
  }
  return "?";
}

const std::vector<SynthScenario>& allSynthScenarios() {
  static const std::vector<SynthScenario> all = {SynthScenario::kHandExercise, SynthScenario::kTomatoSorting,
                                                 SynthScenario::kBoxing, SynthScenario::kPackaging};
  return all;
}

SynthScenario parseSynthScenario(const std::string& text) {
  std::string valid;
  for (SynthScenario s : allSynthScenarios()) {
    if (text == toString(s)) return s;
    valid += (valid.empty() ? "" : ", ") + std::string(toString(s));
  }
  throw std::invalid_argument("unknown synthetic scenario '" + text + "' (valid: " + valid + ")");
}

double naturalDuration(SynthScenario scenario) {
  return makeTask(scenario, 1, twin::standardHumanHand()).script.duration();
}

TeleopLog synthesizeLog(const SynthOptions& o) {
  checkOptions(o);
  const retarget::WristCalibration calibration = retarget::loadWristCalibration(
      o.calibration_path.empty() ? findAssetsDir() + "/calibration/quest_r1pro.yaml" : o.calibration_path);
  const twin::HumanHandModel hand = twin::standardHumanHand();
  const Task task = o.calibration_segment ? withCalibrationSegment(makeTask(o.scenario, o.seed, hand), hand)
                                          : makeTask(o.scenario, o.seed, hand);
  const double duration = o.duration_s > 0 ? o.duration_s : task.script.duration();
  const double jitter = std::min(o.jitter_s, 0.45 / o.rate_hz);
  const Eigen::Matrix3d R_RobotXr = retarget::robotFromOpenXr();
  // A calibration for Unity input gets Unity poses and points (z mirrored).
  const bool unity = calibration.convention == retarget::XrConvention::kUnity;

  TeleopLog log;
  log.task = task.instruction;
  log.meta.operator_name = "synthetic";
  log.meta.robot = "r1pro_tesollo";
  log.meta.hand = "dg5f";
  log.meta.source = "synthetic";
  log.meta.glove_scheme = retarget::ManusScheme::kSdk32;
  log.meta.synthetic = true;
  log.meta.xr_convention = unity ? "unity" : "openxr";
  log.meta.keypoint_frame = "headset";
  log.meta.extra["scenario"] = toString(o.scenario);
  log.meta.extra["seed"] = std::to_string(o.seed);
  log.subtasks = task.script.subtasks(duration);
  if (o.bias_gain > 0 || o.bias_offset_deg > 0) {
    // The truth a calibration is checked against: operatorBias() of these options.
    std::ostringstream bias;
    bias << "gain 1 +- " << o.bias_gain << ", offset +- " << o.bias_offset_deg << " deg, drawn from the seed";
    log.meta.extra["operator_bias"] = bias.str();
  }

  // The operator's hands, sway included, at time t: wrist poses in the head
  // frame and anatomical angles.
  Random sway_rng(o.seed, o.scenario, kSwayStream);
  const std::array<Sway, 2> sway = {Sway(sway_rng), Sway(sway_rng)};
  auto handsAt = [&](double t) {
    std::array<HandTarget, 2> h = task.script.at(t);
    for (int s = 0; s < 2; ++s) {
      const Eigen::Matrix<double, 6, 1> d = sway[s].at(t);
      h[s].p += d.head<3>();
      h[s].q = perturbed(h[s].q, d.tail<3>());
    }
    return h;
  };
  auto controllerAt = [&](HandSide side, const HandTarget& h) {
    return retarget::controllerForWrist(calibration, side, layoutInHead() * isometry(h));
  };

  const std::array<retarget::GloveBias, 2> bias = operatorBias(o);
  const bool biased = o.bias_gain > 0 || o.bias_offset_deg > 0;  // else the readings stay bit for bit
  for (HandSide side : kSides) {
    const int s = TeleopLog::index(side);
    Random glove_rng(o.seed, o.scenario, kGloveStream + s);
    for (double t : sampleTimes(glove_rng, duration, o.rate_hz, jitter, o.dropout_rate)) {
      const std::array<double, 20> deg = twin::anatomicalToManus(handsAt(t)[s].shape, side);
      GloveSample g;
      g.t = t;
      for (int i = 0; i < 20; ++i) {
        const double read = biased ? bias[s].gain[i] * deg[i] + bias[s].offset[i] : deg[i];
        g.values[i] = quantize(read + o.glove_noise_deg * glove_rng.normal(), kGloveResolution);
      }
      log.glove[s].push_back(g);
    }
    Random pose_rng(o.seed, o.scenario, kControllerStream + s);
    for (double t : sampleTimes(pose_rng, duration, o.rate_hz, jitter, o.dropout_rate)) {
      const Eigen::Isometry3d X = controllerAt(side, handsAt(t)[s]);
      PoseSample p;
      p.t = t;
      p.p = quantizePosition(X.translation() + pose_rng.normal3(o.position_noise_m));
      p.q = perturbed(Eigen::Quaterniond(X.linear()), pose_rng.normal3(o.orientation_noise_rad));
      log.controller[s].push_back(p);
    }
    if (o.keypoints) {
      // The human wrist frame rides on the grip: p = X_HeadsetGrip R^T R_HandWrist p_Wrist
      // in OpenXR axes (R: OpenXR to robot axes, R_HandWrist: the wrist in the
      // hand frame, which is the grip in robot axes).
      const Eigen::Matrix3d R_GripWrist = R_RobotXr.transpose() * humanWristInHand(side);
      Random kp_rng(o.seed, o.scenario, kKeypointStream + s);
      for (double t : sampleTimes(kp_rng, duration, o.rate_hz, jitter, o.dropout_rate)) {
        const HandTarget h = handsAt(t)[s];
        const Eigen::Isometry3d X_xr = unity ? retarget::unityToOpenXr(controllerAt(side, h)) : controllerAt(side, h);
        const twin::HandKeypoints k = twin::humanHandKeypoints(hand, h.shape, side);
        KeypointSample kp;
        kp.t = t;
        for (int i = 0; i < 21; ++i) {
          Eigen::Vector3d p = X_xr * (R_GripWrist * k[i]);
          if (unity) p.z() = -p.z();
          kp.points[i] = quantizePosition(p + kp_rng.normal3(o.position_noise_m));
        }
        log.keypoints[s].push_back(kp);
      }
    }
  }

  // The headset in the world (OpenXR stage space): a standing operator's
  // head 1.6 m up, looking 20 deg down at the table, swaying a little.
  Random head_rng(o.seed, o.scenario, kHeadsetStream);
  const Sway head_sway(head_rng);
  const Eigen::Quaterniond look_down(Eigen::AngleAxisd(-20 * kDeg, Eigen::Vector3d::UnitX()));
  for (double t : sampleTimes(head_rng, duration, o.rate_hz, jitter, o.dropout_rate)) {
    const Eigen::Matrix<double, 6, 1> d = head_sway.at(t);
    Eigen::Isometry3d X = Eigen::Isometry3d::Identity();
    X.linear() =
        perturbed(perturbed(look_down, 2 * d.tail<3>()), head_rng.normal3(o.orientation_noise_rad)).toRotationMatrix();
    X.translation() = Eigen::Vector3d(0, 1.6, 0) + 2 * d.head<3>() + head_rng.normal3(o.position_noise_m);
    if (unity) X = retarget::unityToOpenXr(X);  // its own inverse
    PoseSample p;
    p.t = t;
    p.p = quantizePosition(X.translation());
    p.q = Eigen::Quaterniond(X.linear()).normalized();
    log.headset.push_back(p);
  }
  return log;
}

std::array<retarget::GloveBias, 2> operatorBias(const SynthOptions& o) {
  std::array<retarget::GloveBias, 2> bias;
  if (o.bias_gain == 0 && o.bias_offset_deg == 0) return bias;
  synthetic::Random rng(o.seed, o.scenario, synthetic::kBiasStream);
  for (auto& b : bias)
    for (int i = 0; i < 20; ++i) {
      b.gain[i] = 1.0 + rng.uniform(-o.bias_gain, o.bias_gain);
      b.offset[i] = rng.uniform(-o.bias_offset_deg, o.bias_offset_deg);
    }
  return bias;
}

std::vector<std::pair<std::string, SynthOptions>> shippedSampleLogs() {
  std::vector<std::pair<std::string, SynthOptions>> out;
  const std::pair<const char*, SynthScenario> samples[] = {
      {"synthetic_hand_exercise.jsonl", SynthScenario::kHandExercise},
      {"synthetic_tomato_sorting.jsonl", SynthScenario::kTomatoSorting},
      {"synthetic_boxing.jsonl", SynthScenario::kBoxing},
      {"synthetic_packaging.jsonl", SynthScenario::kPackaging},
  };
  for (const auto& [file, scenario] : samples) {
    SynthOptions o;
    o.scenario = scenario;
    o.seed = 1;
    out.emplace_back(file, o);
  }
  return out;
}

}  // namespace egotwin::replay
