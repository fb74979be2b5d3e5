#include "replay/cli/model_commands.h"

#include <nlohmann/json.hpp>

#include <iomanip>
#include <iostream>
#include <limits>
#include <memory>
#include <sstream>
#include <string>
#include <vector>

#include "replay/cli/cli_options.h"
#include "replay/report/inspect.h"
#include "twin/atomic_file.h"
#include "twin/kinematics.h"
#include "twin/urdf_writer.h"

namespace egotwin::cli {
namespace {

using nlohmann::json;

void requireRobot(const replay::RobotRequest& r) {
  if (r.robot.empty() && r.urdf.empty()) throw CLI::RequiredError("--robot or --urdf");
}

// A pose as position (m) and unit quaternion (x, y, z, w), both in W.
json pose(const Eigen::Isometry3d& X) {
  const Eigen::Quaterniond q(X.linear());
  const Eigen::Vector3d p = X.translation();
  return {{"p", {p.x(), p.y(), p.z()}}, {"quat_xyzw", {q.x(), q.y(), q.z(), q.w()}}};
}

// "a,b,c" as nq numbers; throws naming the option.
Eigen::VectorXd parseConfiguration(const std::string& text, const twin::RobotModel& m) {
  std::vector<double> values;
  std::stringstream in(text);
  for (std::string item; std::getline(in, item, ',');) {
    std::size_t used = 0;
    double v = 0;
    try {
      v = std::stod(item, &used);
    } catch (const std::exception&) {
      used = 0;
    }
    if (used == 0 || item.find_first_not_of(" \t", used) != std::string::npos)
      throw CLI::ValidationError("--q", "value " + std::to_string(values.size() + 1) + " ('" + item + "') is not a number");
    values.push_back(v);
  }
  if (static_cast<int>(values.size()) != m.nq)
    throw CLI::ValidationError("--q", "expected " + std::to_string(m.nq) + " values (the robot's coordinates, in " +
                                          "the order `egotwin inspect` lists them), got " + std::to_string(values.size()));
  return Eigen::Map<const Eigen::VectorXd>(values.data(), m.nq);
}

}  // namespace

void addInspectCommand(CLI::App& app, std::function<int()>& command) {
  struct Args {
    replay::RobotRequest robot;
    bool json = false;
    std::string write_urdf;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand("inspect", "links, joints, DoF per group, cameras, mass, meshes and warnings of a robot");
  addRobotOptions(cmd, args->robot);
  cmd->add_flag("--json", args->json,
                "print the report as JSON, with the link pairs that may collide (self_contact_pairs, audit_pairs)");
  cmd->add_option("--write-urdf", args->write_urdf,
                  "also write the compiled robot (arm and mounted hands as one tree, same names) as one URDF file");
  cmd->callback([args, &command] {
    requireRobot(args->robot);
    command = [args] {
      const auto model = replay::loadRobot(args->robot);
      if (!args->write_urdf.empty()) twin::writeFileAtomically(args->write_urdf, twin::writeUrdf(*model));
      json report = replay::inspectReport(*model);
      if (args->json) {
        report.update(replay::collisionPairsReport(model));
        std::cout << report.dump(2) << "\n";
      } else {
        std::cout << replay::inspectText(report);
      }
      return 0;
    };
  });
}

void addFkCommand(CLI::App& app, std::function<int()>& command) {
  struct Args {
    replay::RobotRequest robot;
    std::string q;
  };
  auto args = std::make_shared<Args>();
  auto* cmd = app.add_subcommand(
      "fk", "forward kinematics: every link's and frame's pose in the root link frame W, as JSON (m, quaternion x y z w)");
  addRobotOptions(cmd, args->robot);
  cmd->add_option("--q", args->q,
                  "the configuration: nq comma-separated values (rad or m) in coordinate order; default: the neutral "
                  "configuration. Mimic followers are taken as given");
  cmd->callback([args, &command] {
    requireRobot(args->robot);
    command = [args] {
      const auto model = replay::loadRobot(args->robot);
      const Eigen::VectorXd q = args->q.empty() ? model->neutralConfiguration() : parseConfiguration(args->q, *model);
      twin::KinematicsData data(*model);
      twin::forwardKinematics(*model, q, data);
      json links = json::object(), frames = json::object();
      for (std::size_t l = 0; l < model->link_name.size(); ++l) links[model->link_name[l]] = pose(data.X_WL[l]);
      for (std::size_t f = 0; f < model->frame_name.size(); ++f) frames[model->frame_name[f]] = pose(data.X_WF[f]);
      std::vector<double> qv(q.data(), q.data() + q.size());
      std::cout << json{{"robot", model->name}, {"q", qv}, {"links", links}, {"frames", frames}}.dump(1) << "\n";
      return 0;
    };
  });
}

}  // namespace egotwin::cli
