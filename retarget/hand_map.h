// Hand maps: human hand angles straight into robot hand joints, as data.
// A YAML file per hand and input source (assets/maps/, docs/hand-maps.md)
// becomes a validated HandMapConfig; build() binds it to one hand of a
// RobotModel; map() turns one sample into joint targets.
//
// Ports: in  20 input values per sample (Manus glove degrees, or angles
//            from keypoints in radians), a side;
//        out HandTargets: a target per mapped joint, before and after
//            clamping to the robot's limits, and which were clamped.
// Called by `egotwin map`, the replay and the server's stream.
//
// Per output joint (one formula case chosen by its conditions):
//   value = unit * scale * (sum_i weight_i * f(x[input_i]) + offset) * sign[side]
// with x the inputs after per-side negation, f = |.| where a term says so,
// unit = pi/180 for degree inputs. Then the no-back-bending rule (a value
// whose pre-sign part is negative becomes 0) and clamping to the joint's limits.
#pragma once

#include <Eigen/Core>

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "twin/hand_side.h"
#include "twin/pose_repair_options.h"
#include "twin/robot_model.h"

namespace egotwin::retarget {

enum class HandMapInput {
  kManus,           // 20 Manus ergonomics values, slot order (retarget/manus.h)
  kKeypointAngles,  // 20 angles from keypoints in DG-5F joint order (retarget/keypoint_angles.h)
};
enum class AngleUnit { kDegree, kRadian };

struct HandMapTerm {
  int input = 0;        // 0..19
  double weight = 1.0;
  bool abs = false;     // use |x[input]|
};

struct HandMapCondition {
  int input = 0;
  bool above = true;    // x[input] > threshold; else x[input] < threshold
  double threshold = 0; // input units
};

// One formula; the first case whose conditions all hold is used, and the
// last case of an output has none (the otherwise branch).
struct HandMapCase {
  std::vector<HandMapCondition> when;
  std::vector<HandMapTerm> terms;
  double offset = 0;  // input units
  double scale = 1;
};

struct HandMapOutput {
  std::string joint;          // the joint's short name, put into the side's pattern
  std::vector<HandMapCase> cases;
  double sign_left = 1, sign_right = 1;
  bool no_back_bending = false;
};

struct HandMapConfig {
  std::string name;
  std::string description;
  std::string file;             // where it was read from
  std::string robot;            // the robot preset it is written for
  HandMapInput input = HandMapInput::kManus;
  AngleUnit unit = AngleUnit::kDegree;
  std::string pattern_left, pattern_right;  // robot joint name, "{}" = output joint
  std::vector<int> negate_left, negate_right;  // inputs negated on that side first
  double max_abs_input = 180;   // input units; beyond it a sample is a glitch
  bool clamp = true;            // clamp to the robot joint limits
  std::vector<HandMapOutput> outputs;
  // The `repair:` block: how --repair repairs this map's poses
  // (docs/hand-maps.md); unset where the file has none (the defaults then).
  std::optional<twin::PoseRepairOptions> repair;

  std::string robotJoint(const std::string& joint, twin::HandSide side) const;
};

// Reads and validates a hand map file. Throws twin::ModelError naming the
// file, line and field at fault.
HandMapConfig loadHandMap(const std::string& path);
// A preset name (`manus_dg5f_egopi`) in maps_dir, or a path to a YAML file;
// throws naming the presets when neither exists.
std::string resolveHandMap(const std::string& name_or_path, const std::string& maps_dir);
std::vector<std::string> listHandMaps(const std::string& maps_dir);

// One sample's result.
struct HandTargets {
  Eigen::VectorXd q;          // rad, per output (config order), after clamping
  Eigen::VectorXd unclamped;  // rad, per output, before clamping
  std::vector<std::uint8_t> clamped;        // per output
  std::vector<std::uint8_t> back_bend_zeroed;  // per output
  int clamped_count = 0;
  bool valid = false;         // false: the sample was refused; q holds the last good targets
  std::string problem;        // why a sample was refused
};

class HandMap {
 public:
  // Binds the config to one hand of the model. Throws twin::ModelError for
  // a joint the robot lacks (listing the hand joints it has) or one that
  // is a mimic follower.
  HandMap(const HandMapConfig& config, std::shared_ptr<const twin::RobotModel> model,
          twin::HandSide side);

  const HandMapConfig& config() const { return config_; }
  twin::HandSide side() const { return side_; }
  const twin::RobotModel& model() const { return *model_; }
  int outputs() const { return static_cast<int>(out_.size()); }
  int coordinate(int output) const { return out_[output].q; }  // robot q index
  const std::string& jointName(int output) const { return out_[output].name; }

  // Targets at all-zero robot joints (clamped), for a HandTargets before any sample.
  HandTargets initialTargets() const;

  // Maps one sample (20 values in the config's input units). A sample with
  // a non-finite value or one beyond max_abs_input is refused: `out` keeps
  // its targets, valid = false and problem says why (count it per frame).
  // Allocates nothing when `out` came from initialTargets().
  void map(const double* values, int count, HandTargets& out) const;

  // Writes the targets into a robot configuration and applies the mimic
  // followers of the mapped joints.
  void apply(const HandTargets& targets, Eigen::VectorXd& q) const;

 private:
  struct Term { int input; double weight; bool abs; };
  struct Condition { int input; bool above; double threshold; };
  struct Case {
    int first_condition, conditions, first_term, terms;
    double offset, factor;  // factor = unit * scale
  };
  struct Output {
    std::string name;
    int q;
    int first_case, cases;
    double sign;
    bool no_back_bending;
    double lower, upper;
  };

  HandMapConfig config_;
  std::shared_ptr<const twin::RobotModel> model_;
  twin::HandSide side_;
  std::vector<Output> out_;
  std::vector<Case> cases_;
  std::vector<Term> terms_;
  std::vector<Condition> conditions_;
  std::vector<double> input_sign_;  // per input, +-1
};

}  // namespace egotwin::retarget
