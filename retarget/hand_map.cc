#include "retarget/hand_map.h"

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <set>

#include "twin/errors.h"
#include "twin/yaml_file.h"

namespace egotwin::retarget {
namespace fs = std::filesystem;
using twin::HandSide;
using twin::ModelError;
using twin::YamlField;

namespace {

constexpr int kInputs = 20;

int inputIndex(const YamlField& f) {
  const double v = f.number();
  if (v != std::floor(v) || v < 0 || v >= kInputs)
    f.fail("expected an input index 0..19, got " + f.node.as<std::string>());
  return static_cast<int>(v);
}

std::vector<int> inputIndices(const YamlField& f) {
  if (!f.node.IsSequence()) f.fail("expected a list of input indices 0..19");
  std::vector<int> v;
  for (size_t i = 0; i < f.node.size(); ++i) v.push_back(inputIndex(f.at(i)));
  return v;
}

// A non-empty list field.
void requireList(const YamlField& f, const char* what) {
  if (!f.node.IsSequence() || f.node.size() == 0) f.fail(std::string("expected a non-empty list of ") + what);
}

// A formula: an entry of `cases`, or an output's own terms, offset and
// scale (whose keys the output has checked).
HandMapCase readCase(const YamlField& f, bool check_keys = true) {
  if (check_keys) f.allowOnly({"when", "terms", "offset", "scale"});
  HandMapCase c;
  const YamlField terms = f["terms"];
  requireList(terms, "terms");
  for (size_t i = 0; i < terms.node.size(); ++i) {
    const YamlField t = terms.at(i);
    t.allowOnly({"input", "weight", "abs"});
    c.terms.push_back({inputIndex(t["input"]), t["weight"].number(1.0), t["abs"].flag(false)});
  }
  c.offset = f["offset"].number(0.0);
  c.scale = f["scale"].number(1.0);
  if (f.has("when")) {
    const YamlField when = f["when"];
    requireList(when, "conditions");
    for (size_t i = 0; i < when.node.size(); ++i) {
      const YamlField w = when.at(i);
      w.allowOnly({"input", "above", "below"});
      const bool above = w.has("above");
      if (above == w.has("below")) w.fail("expected exactly one of 'above' or 'below'");
      c.when.push_back({inputIndex(w["input"]), above, w[above ? "above" : "below"].number()});
    }
  }
  return c;
}

std::vector<double> readSigns(const YamlField& f, size_t outputs) {
  std::vector<double> signs(outputs, 1.0);
  if (!f.node.IsSequence() || f.node.size() != outputs)
    f.fail("expected a list of " + std::to_string(outputs) + " signs (one per output)");
  for (size_t i = 0; i < outputs; ++i) {
    signs[i] = f.at(i).number();
    if (signs[i] != 1 && signs[i] != -1) f.at(i).fail("expected 1 or -1");
  }
  return signs;
}

// The `repair:` block: lengths in mm as a person writes them, the rest as
// PoseRepairOptions holds it; each checked as the solver will check it.
twin::PoseRepairOptions readRepair(const YamlField& f) {
  f.allowOnly({"margin_mm", "allowed_depth_mm", "tolerance_mm", "activation_mm", "smoothness", "max_iterations",
               "step_rad", "max_sweeps"});
  twin::PoseRepairOptions o;
  auto length = [&](const char* key, double& into, bool positive) {
    if (!f.has(key)) return;
    const double mm = f[key].number();
    if (positive ? !(mm > 0) : !(mm >= 0)) f[key].fail(positive ? "expected a positive length (mm)" : "expected a length >= 0 (mm)");
    into = mm / 1000.0;
  };
  length("margin_mm", o.margin, false);
  length("allowed_depth_mm", o.allowed_depth, false);
  length("tolerance_mm", o.tolerance, true);
  length("activation_mm", o.activation, false);
  if (f.has("smoothness")) {
    o.smoothness = f["smoothness"].number();
    if (!(o.smoothness >= 0)) f["smoothness"].fail("expected a number >= 0");
  }
  if (f.has("step_rad")) {
    o.step = f["step_rad"].number();
    if (!(o.step > 0)) f["step_rad"].fail("expected a positive angle (rad)");
  }
  for (const char* key : {"max_iterations", "max_sweeps"}) {
    if (!f.has(key)) continue;
    const double v = f[key].number();
    if (!(v >= 1) || v != std::floor(v) || v > 1e6) f[key].fail("expected a whole number from 1 to 1000000");
    (key[4] == 'i' ? o.max_iterations : o.max_sweeps) = static_cast<int>(v);
  }
  return o;
}

}  // namespace

std::string HandMapConfig::robotJoint(const std::string& joint, HandSide side) const {
  std::string name = side == HandSide::kLeft ? pattern_left : pattern_right;
  const auto at = name.find("{}");
  return name.replace(at, 2, joint);
}

HandMapConfig loadHandMap(const std::string& path) {
  const YAML::Node root = twin::loadYamlFile(path, "hand map");
  const YamlField top{root, "", path};
  top.allowOnly({"name", "description", "robot", "input", "units", "joints", "negate_inputs", "signs",
                 "no_back_bending", "max_abs_input", "clamp", "outputs", "repair"});
  HandMapConfig c;
  c.file = path;
  c.name = top["name"].text();
  if (top.has("description")) c.description = top["description"].text();
  if (top.has("robot")) c.robot = top["robot"].text();

  const std::string input = top["input"].text();
  if (input == "manus") c.input = HandMapInput::kManus;
  else if (input == "keypoint_angles") c.input = HandMapInput::kKeypointAngles;
  else top["input"].fail("unknown input '" + input + "' (valid: manus, keypoint_angles)");

  const std::string units = top["units"].text();
  if (units == "deg") c.unit = AngleUnit::kDegree;
  else if (units == "rad") c.unit = AngleUnit::kRadian;
  else top["units"].fail("unknown units '" + units + "' (valid: deg, rad)");
  c.max_abs_input = top["max_abs_input"].number(c.unit == AngleUnit::kDegree ? 180.0 : M_PI);
  c.clamp = top["clamp"].flag(true);
  if (top.has("repair")) c.repair = readRepair(top["repair"]);

  const YamlField joints = top["joints"];
  joints.allowOnly({"left", "right"});
  for (const char* side : {"left", "right"}) {
    const std::string pattern = joints[side].text();
    if (pattern.find("{}") == std::string::npos)
      joints[side].fail("expected a joint name pattern with '{}' where the output's joint goes");
    (side[0] == 'l' ? c.pattern_left : c.pattern_right) = pattern;
  }

  if (top.has("negate_inputs")) {
    const YamlField neg = top["negate_inputs"];
    neg.allowOnly({"left", "right"});
    if (neg.has("left")) c.negate_left = inputIndices(neg["left"]);
    if (neg.has("right")) c.negate_right = inputIndices(neg["right"]);
  }

  const YamlField outputs = top["outputs"];
  requireList(outputs, "outputs");
  std::set<std::string> seen;
  for (size_t i = 0; i < outputs.node.size(); ++i) {
    const YamlField o = outputs.at(i);
    o.allowOnly({"joint", "terms", "offset", "scale", "cases"});
    HandMapOutput out;
    out.joint = o["joint"].text();
    if (!seen.insert(out.joint).second) o["joint"].fail("joint '" + out.joint + "' is mapped twice");
    if (o.has("cases")) {
      if (o.has("terms") || o.has("offset") || o.has("scale"))
        o.fail("give either 'cases' or 'terms' (with 'offset' and 'scale'), not both");
      const YamlField cases = o["cases"];
      requireList(cases, "cases");
      for (size_t k = 0; k < cases.node.size(); ++k) out.cases.push_back(readCase(cases.at(k)));
      for (size_t k = 0; k + 1 < out.cases.size(); ++k)
        if (out.cases[k].when.empty())
          cases.at(k).fail("only the last case may go without 'when' (it would hide the cases after it)");
      if (!out.cases.back().when.empty())
        cases.at(out.cases.size() - 1).fail("the last case must have no 'when': it is the otherwise branch");
    } else {
      if (o.has("when")) o.fail("'when' belongs inside 'cases'");
      out.cases.push_back(readCase(o, false));
    }
    c.outputs.push_back(std::move(out));
  }

  std::vector<double> left(c.outputs.size(), 1.0), right = left;
  if (top.has("signs")) {
    const YamlField signs = top["signs"];
    signs.allowOnly({"left", "right"});
    if (signs.has("left")) left = readSigns(signs["left"], c.outputs.size());
    if (signs.has("right")) right = readSigns(signs["right"], c.outputs.size());
  }
  for (size_t i = 0; i < c.outputs.size(); ++i) {
    c.outputs[i].sign_left = left[i];
    c.outputs[i].sign_right = right[i];
  }

  if (top.has("no_back_bending")) {
    const YamlField nbb = top["no_back_bending"];
    nbb.allowOnly({"except"});
    std::set<std::string> exempt;
    if (nbb.has("except")) {
      for (const std::string& j : nbb["except"].texts()) {
        if (!seen.count(j)) nbb["except"].fail("'" + j + "' is not an output joint");
        exempt.insert(j);
      }
    }
    for (auto& o : c.outputs) o.no_back_bending = !exempt.count(o.joint);
  }
  return c;
}

std::string resolveHandMap(const std::string& name_or_path, const std::string& maps_dir) {
  if (fs::exists(name_or_path) && fs::is_regular_file(name_or_path)) return name_or_path;
  const fs::path preset = fs::path(maps_dir) / (name_or_path + ".yaml");
  if (name_or_path.find('/') == std::string::npos && fs::exists(preset)) return preset.string();
  std::string valid;
  for (const auto& n : listHandMaps(maps_dir)) valid += (valid.empty() ? "" : ", ") + n;
  throw ModelError(name_or_path, "", "no such hand map file or preset (presets: " + valid + ")");
}

std::vector<std::string> listHandMaps(const std::string& maps_dir) {
  return twin::yamlPresetNames(maps_dir);
}

HandMap::HandMap(const HandMapConfig& config, std::shared_ptr<const twin::RobotModel> model, HandSide side)
    : config_(config), model_(std::move(model)), side_(side), input_sign_(kInputs, 1.0) {
  const twin::RobotModel& m = *model_;
  for (int i : side == HandSide::kLeft ? config.negate_left : config.negate_right) input_sign_[i] = -1.0;
  const double unit = config.unit == AngleUnit::kDegree ? M_PI / 180.0 : 1.0;
  for (size_t i = 0; i < config.outputs.size(); ++i) {
    const HandMapOutput& o = config.outputs[i];
    const std::string name = config.robotJoint(o.joint, side);
    const int j = m.findJoint(name);
    if (j < 0 || m.joint_q[j] < 0) {
      // Name the hand's joints: the ones the pattern would reach.
      const std::string pattern = side == HandSide::kLeft ? config.pattern_left : config.pattern_right;
      const std::string prefix = pattern.substr(0, pattern.find("{}"));
      std::string valid;
      for (int c = 0; c < m.nq; ++c) {
        const std::string& jn = m.joint_name[m.q_joint[c]];
        if (jn.rfind(prefix, 0) == 0 && !m.isMimic(c)) valid += (valid.empty() ? "" : ", ") + jn;
      }
      throw ModelError(config.file, "outputs[" + std::to_string(i) + "].joint",
                       "robot '" + m.name + "' has no movable joint '" + name + "' (" + toString(side) +
                           " hand joints: " + (valid.empty() ? "none match '" + pattern + "'" : valid) + ")");
    }
    const int q = m.joint_q[j];
    if (m.isMimic(q))
      throw ModelError(config.file, "outputs[" + std::to_string(i) + "].joint",
                       "'" + name + "' follows '" + m.joint_name[m.q_joint[m.q_mimic_leader[q]]] +
                           "' (a mimic joint): map its leader");
    Output out{name, q, static_cast<int>(cases_.size()), static_cast<int>(o.cases.size()),
               side == HandSide::kLeft ? o.sign_left : o.sign_right, o.no_back_bending,
               config.clamp ? m.q_lower[q] : -INFINITY, config.clamp ? m.q_upper[q] : INFINITY};
    for (const HandMapCase& c : o.cases) {
      cases_.push_back({static_cast<int>(conditions_.size()), static_cast<int>(c.when.size()),
                        static_cast<int>(terms_.size()), static_cast<int>(c.terms.size()), c.offset,
                        unit * c.scale});
      for (const auto& w : c.when) conditions_.push_back({w.input, w.above, w.threshold});
      for (const auto& t : c.terms) terms_.push_back({t.input, t.weight, t.abs});
    }
    out_.push_back(std::move(out));
  }
}

HandTargets HandMap::initialTargets() const {
  HandTargets t;
  const int n = outputs();
  t.q = Eigen::VectorXd::Zero(n);
  for (int i = 0; i < n; ++i) t.q[i] = std::clamp(0.0, out_[i].lower, out_[i].upper);
  t.unclamped = Eigen::VectorXd::Zero(n);
  t.clamped.assign(n, 0);
  t.back_bend_zeroed.assign(n, 0);
  t.problem.reserve(128);
  return t;
}

void HandMap::map(const double* values, int count, HandTargets& out) const {
  if (out.q.size() != outputs()) out = initialTargets();
  out.problem.clear();
  if (count != kInputs) {
    out.valid = false;
    out.problem = "expected 20 input values, got " + std::to_string(count);
    return;
  }
  double x[kInputs];
  for (int i = 0; i < kInputs; ++i) {
    if (!std::isfinite(values[i]) || std::abs(values[i]) > config_.max_abs_input) {
      out.valid = false;
      out.problem = "input " + std::to_string(i) + (std::isfinite(values[i]) ? " is beyond +-" : " is not finite") +
                    (std::isfinite(values[i]) ? std::to_string(config_.max_abs_input) : "");
      return;
    }
    x[i] = values[i] * input_sign_[i];
  }
  out.valid = true;
  out.clamped_count = 0;
  for (int o = 0; o < outputs(); ++o) {
    const Output& spec = out_[o];
    const Case* chosen = &cases_[spec.first_case + spec.cases - 1];
    for (int k = 0; k < spec.cases; ++k) {
      const Case& c = cases_[spec.first_case + k];
      bool holds = true;
      for (int w = 0; w < c.conditions && holds; ++w) {
        const Condition& cond = conditions_[c.first_condition + w];
        holds = cond.above ? x[cond.input] > cond.threshold : x[cond.input] < cond.threshold;
      }
      if (holds) {
        chosen = &c;
        break;
      }
    }
    double sum = chosen->offset;
    for (int t = 0; t < chosen->terms; ++t) {
      const Term& term = terms_[chosen->first_term + t];
      sum += term.weight * (term.abs ? std::abs(x[term.input]) : x[term.input]);
    }
    double v = chosen->factor * sum;
    out.back_bend_zeroed[o] = spec.no_back_bending && v < 0;
    if (out.back_bend_zeroed[o]) v = 0;
    v *= spec.sign;
    out.unclamped[o] = v;
    out.q[o] = std::clamp(v, spec.lower, spec.upper);
    out.clamped[o] = out.q[o] != v;
    out.clamped_count += out.clamped[o];
  }
}

void HandMap::apply(const HandTargets& targets, Eigen::VectorXd& q) const {
  for (int o = 0; o < outputs(); ++o) q[out_[o].q] = targets.q[o];
  model_->applyMimic(q);
}

}  // namespace egotwin::retarget
