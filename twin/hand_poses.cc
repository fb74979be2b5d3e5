#include "twin/hand_poses.h"

#include <cmath>
#include <stdexcept>

#include "twin/errors.h"
#include "twin/yaml_file.h"

namespace egotwin::twin {

std::vector<HandPose> loadHandPoses(const std::string& path) {
  const YAML::Node root = loadYamlFile(path, "hand poses file");
  if (!root.IsMap()) throw ModelError(path, "", "expected a mapping of pose name to joint angles");
  std::vector<HandPose> poses;
  for (const auto& kv : root) {
    HandPose pose;
    pose.name = kv.first.as<std::string>();
    if (!kv.second.IsMap())
      throw ModelError(path, yamlWhere(kv.second, pose.name), "expected a mapping of joint name to angle (rad)");
    for (const auto& joint : kv.second) {
      const auto name = joint.first.as<std::string>();
      double v = 0;
      if (!joint.second.IsScalar() || !YAML::convert<double>::decode(joint.second, v) || !std::isfinite(v))
        throw ModelError(path, yamlWhere(joint.second, pose.name + "." + name), "expected a finite number (rad)");
      pose.joints[name] = v;
    }
    poses.push_back(std::move(pose));
  }
  return poses;
}

const HandPose& findHandPose(const std::vector<HandPose>& poses, const std::string& name,
                             const std::string& path) {
  std::string valid;
  for (const auto& p : poses) {
    if (p.name == name) return p;
    valid += (valid.empty() ? "" : ", ") + p.name;
  }
  throw ModelError(path, "", "no pose '" + name + "'; poses are: " + valid);
}

int applyHandPose(const RobotModel& model, const HandPose& pose, Eigen::VectorXd& q) {
  int set = 0;
  for (const auto& [joint, value] : pose.joints) {
    const int j = model.findJoint(joint);
    if (j < 0 || model.joint_q[j] < 0) continue;
    const int c = model.joint_q[j];
    if (value < model.q_lower[c] - 1e-9 || value > model.q_upper[c] + 1e-9)
      throw std::out_of_range("pose '" + pose.name + "': " + joint + " = " + std::to_string(value) +
                              " is outside its limits");
    q[c] = value;
    ++set;
  }
  model.applyMimic(q);
  return set;
}

}  // namespace egotwin::twin
