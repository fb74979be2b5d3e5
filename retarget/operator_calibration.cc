#include "retarget/operator_calibration.h"

#include <Eigen/Dense>

#include <cmath>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include "twin/errors.h"
#include "twin/yaml_file.h"

namespace egotwin::retarget {

namespace {

// The known readings' term, relative to the targets' (rad per input unit):
// a tenth of what a target off by one input unit through a unit-scale map
// weighs, so the targets decide wherever the map sees an input.
double readingWeight(const HandMap& map) {
  return (map.config().unit == AngleUnit::kDegree ? M_PI / 180.0 : 1.0) * 0.1;
}

Eigen::VectorXd targetsOf(const HandMap& map, const std::array<double, 20>& values) {
  HandTargets t = map.initialTargets();
  map.map(values.data(), 20, t);
  return t.unclamped;
}

// Parameters: gain[0..19], offset[0..19].
GloveBias biasOf(const Eigen::VectorXd& p) {
  GloveBias b;
  for (int i = 0; i < 20; ++i) b.gain[i] = p[i], b.offset[i] = p[20 + i];
  return b;
}

// The gains' pull to 1 (rad per unit of gain): next to a target term of
// about a radian per unit of gain for a value spanning 60 deg, negligible.
constexpr double kGainPrior = 1e-3;

Eigen::VectorXd residuals(const HandMap& map, const std::vector<CalibrationPose>& poses,
                          const std::vector<Eigen::VectorXd>& known_targets, const GloveBias& bias) {
  const int n = map.outputs();
  const double w = readingWeight(map);
  Eigen::VectorXd r(poses.size() * (n + 20) + 20);
  for (std::size_t p = 0; p < poses.size(); ++p) {
    const std::array<double, 20> x = bias.correct(poses[p].measured);
    r.segment(p * (n + 20), n) = targetsOf(map, x) - known_targets[p];
    for (int i = 0; i < 20; ++i) r[p * (n + 20) + n + i] = w * (x[i] - poses[p].known[i]);
  }
  for (int i = 0; i < 20; ++i) r[poses.size() * (n + 20) + i] = kGainPrior * (bias.gain[i] - 1.0);
  return r;
}

}  // namespace

std::array<double, 20> GloveBias::correct(const std::array<double, 20>& reading) const {
  std::array<double, 20> x;
  for (int i = 0; i < 20; ++i) x[i] = (reading[i] - offset[i]) / gain[i];
  return x;
}

CalibrationFit fitGloveBias(const HandMap& map, const std::vector<CalibrationPose>& poses) {
  if (poses.size() < 2)
    throw std::invalid_argument("operator calibration: " + std::to_string(poses.size()) +
                                " calibration pose(s); a gain and an offset per value need at least 2");
  std::vector<Eigen::VectorXd> known;
  for (const auto& p : poses) known.push_back(targetsOf(map, p.known));
  const int n = map.outputs();

  Eigen::VectorXd params(40);
  for (int i = 0; i < 20; ++i) params[i] = 1.0, params[20 + i] = 0.0;
  Eigen::VectorXd r = residuals(map, poses, known, biasOf(params));
  CalibrationFit fit;
  auto rmsTargets = [&](const Eigen::VectorXd& res) {
    double s = 0;
    for (std::size_t p = 0; p < poses.size(); ++p) s += res.segment(p * (n + 20), n).squaredNorm();
    return std::sqrt(s / double(poses.size() * std::max(n, 1)));
  };
  fit.rms_target_rad_before = rmsTargets(r);
  double lambda = 1e-3;
  bool converged = false;
  for (int it = 0; it < 50 && !converged; ++it) {
    ++fit.iterations;
    // Forward differences; the map is piecewise linear in the readings.
    Eigen::MatrixXd J(r.size(), 40);
    for (int k = 0; k < 40; ++k) {
      Eigen::VectorXd q = params;
      const double h = 1e-6 * std::max(1.0, std::abs(params[k]));
      q[k] += h;
      J.col(k) = (residuals(map, poses, known, biasOf(q)) - r) / h;
    }
    const Eigen::MatrixXd A = J.transpose() * J;
    const Eigen::VectorXd g = J.transpose() * r;
    bool improved = false;
    for (int tries = 0; tries < 10 && !improved; ++tries) {
      Eigen::MatrixXd D = A;
      D.diagonal() += lambda * (A.diagonal().array() + 1e-9).matrix();
      const Eigen::VectorXd step = D.ldlt().solve(-g);
      Eigen::VectorXd next = params + step;
      for (int i = 0; i < 20; ++i) next[i] = std::max(next[i], 0.05);  // a gain stays positive
      const Eigen::VectorXd r_next = residuals(map, poses, known, biasOf(next));
      if (r_next.squaredNorm() < r.squaredNorm()) {
        const double gain = r.squaredNorm() - r_next.squaredNorm();
        params = next;
        r = r_next;
        lambda = std::max(lambda / 3, 1e-9);
        improved = true;
        converged = gain < 1e-14 * std::max(1.0, r.squaredNorm()) || step.norm() < 1e-10;
      } else {
        lambda *= 10;
      }
    }
    if (!improved) break;
  }
  fit.bias = biasOf(params);
  for (int i = 0; i < 20; ++i) {
    double lo = poses[0].known[i], hi = lo;
    for (const auto& p : poses) lo = std::min(lo, p.known[i]), hi = std::max(hi, p.known[i]);
    fit.gain_identified[i] = hi - lo >= kGainSpan;
    if (!fit.gain_identified[i]) fit.bias.gain[i] = 1.0;  // what the prior held it to, exactly
  }
  fit.rms_target_rad = rmsTargets(r);
  double s = 0;
  for (const auto& p : poses) {
    const auto x = fit.bias.correct(p.measured);
    for (int i = 0; i < 20; ++i) s += (x[i] - p.known[i]) * (x[i] - p.known[i]);
  }
  fit.rms_reading = std::sqrt(s / double(poses.size() * 20));
  return fit;
}

OperatorCalibration loadOperatorCalibration(const std::string& path) {
  const YAML::Node root = twin::loadYamlFile(path, "operator calibration");
  const twin::YamlField top{root, "", path};
  top.allowOnly({"hand_map", "left", "right"});
  OperatorCalibration c;
  c.file = path;
  if (top.has("hand_map")) c.hand_map = top["hand_map"].text();
  for (int s = 0; s < 2; ++s) {
    const char* side = s == 0 ? "left" : "right";
    if (!top.has(side)) continue;
    const twin::YamlField hand = top[side];
    hand.allowOnly({"gain", "offset"});
    GloveBias b;
    const std::vector<double> gain = hand["gain"].numbers(20), offset = hand["offset"].numbers(20);
    for (int i = 0; i < 20; ++i) {
      if (!(gain[i] > 0)) hand["gain"].at(i).fail("expected a positive gain");
      b.gain[i] = gain[i];
      b.offset[i] = offset[i];
    }
    c.hands[s] = b;
  }
  if (!c.hands[0] && !c.hands[1]) top.fail("neither 'left' nor 'right': an overlay corrects at least one hand");
  return c;
}

std::string operatorCalibrationYaml(const OperatorCalibration& c, const std::string& comment) {
  std::ostringstream y;
  std::istringstream lines(comment);
  for (std::string line; std::getline(lines, line);) y << "# " << line << "\n";
  if (!c.hand_map.empty()) y << "hand_map: " << c.hand_map << "\n";
  y << std::setprecision(10);
  for (int s = 0; s < 2; ++s) {
    if (!c.hands[s]) continue;
    y << (s == 0 ? "left" : "right") << ":\n";
    for (const char* field : {"gain", "offset"}) {
      y << "  " << field << ": [";
      for (int i = 0; i < 20; ++i) {
        const double v = field[0] == 'g' ? c.hands[s]->gain[i] : c.hands[s]->offset[i];
        y << (i ? ", " : "") << v;
      }
      y << "]\n";
    }
  }
  return y.str();
}

}  // namespace egotwin::retarget
