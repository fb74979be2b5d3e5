// The egotwin command line: one small function per command, reached
// through a table.
#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include <filesystem>
#include <functional>
#include <iostream>

#include "replay/inspect.h"
#include "replay/output_files.h"
#include "replay/robot_loading.h"
#include "twin/bullet_world.h"

namespace fs = std::filesystem;
using egotwin::replay::RobotRequest;

namespace {

void addModelSourceOption(CLI::App* cmd, std::string& source) {
  cmd->add_option("--model-source", source,
                  "embedded (the models in assets/models, the default) or vendor (the vendor URDFs, "
                  "found on the model path); overrides the robot config's model_source")
      ->check(CLI::IsMember({"embedded", "vendor"}));
}

void addModelOptions(CLI::App* cmd, RobotRequest& r) {
  cmd->add_option("--model-path", r.model_path,
                  "folder searched for package:// files (repeatable; after it EGOTWIN_MODEL_PATH, "
                  "ROS_PACKAGE_PATH, and the folders beside the URDF)");
  cmd->add_flag("--allow-missing-meshes", r.allow_missing_meshes,
                "load links whose mesh files are missing without that geometry, with a warning");
  addModelSourceOption(cmd, r.model_source);
}

struct InspectArgs {
  RobotRequest robot;
  bool json = false;
};

int runInspect(const InspectArgs& a) {
  const auto model = egotwin::replay::loadRobot(a.robot);
  const auto report = egotwin::replay::inspectReport(*model);
  std::cout << (a.json ? report.dump(2) + "\n" : egotwin::replay::inspectText(report));
  return 0;
}

struct DemoArgs {
  std::string out = "egotwin-demo";
  std::vector<std::string> model_path;
  std::string model_source;
};

// Loads both presets, reports them as `inspect` does, and holds each in the
// Bullet world for a second of simulated time under PD control.
int runDemo(const DemoArgs& a) {
  for (const std::string preset : {"r1pro_tesollo", "r1pro_inspire"}) {
    RobotRequest request;
    request.robot = preset;
    request.model_path = a.model_path;
    request.model_source = a.model_source;
    const auto model = egotwin::replay::loadRobot(request);
    const auto report = egotwin::replay::inspectReport(*model);
    std::cout << egotwin::replay::inspectText(report);

    egotwin::twin::World world(model);
    const Eigen::VectorXd q0 = model->neutralConfiguration();
    for (int i = 0; i < 100; ++i) world.control(q0);
    const double drift = (world.state().q - q0).cwiseAbs().maxCoeff();
    std::cout << "  held the neutral pose for " << world.time() << " s at "
              << world.options().physics_hz << " Hz: largest joint error " << drift << "\n";

    const fs::path path = fs::path(a.out) / (preset + ".inspect.json");
    egotwin::replay::writeFileAtomically(path.string(), report.dump(2) + "\n");
    std::cout << "  wrote " << path.string() << "\n";
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"egotwin: a digital twin of the Galaxea R1 Pro with dexterous hands, for teleoperation data"};
  app.require_subcommand(1);
  std::function<int()> command;

  InspectArgs inspect;
  auto* inspect_cmd = app.add_subcommand(
      "inspect", "links, joints, DoF per group, cameras, mass, meshes and warnings of a robot");
  auto* robot_opt = inspect_cmd->add_option("--robot", inspect.robot.robot,
                                            "preset name (r1pro_tesollo, r1pro_inspire) or robot config file");
  auto* urdf_opt = inspect_cmd->add_option("--urdf", inspect.robot.urdf, "a bare URDF file");
  robot_opt->excludes(urdf_opt);
  inspect_cmd->add_flag("--json", inspect.json, "print the report as JSON");
  addModelOptions(inspect_cmd, inspect.robot);
  inspect_cmd->callback([&] {
    if (inspect.robot.robot.empty() && inspect.robot.urdf.empty())
      throw CLI::RequiredError("--robot or --urdf");
    command = [&] { return runInspect(inspect); };
  });

  DemoArgs demo;
  auto* demo_cmd = app.add_subcommand("demo", "load both presets, report and simulate them, write under --out");
  demo_cmd->add_option("--out", demo.out, "output folder")->capture_default_str();
  demo_cmd->add_option("--model-path", demo.model_path, "folder searched for package:// files (repeatable)");
  addModelSourceOption(demo_cmd, demo.model_source);
  demo_cmd->callback([&] { command = [&] { return runDemo(demo); }; });

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    return app.exit(e);
  }
  try {
    return command();
  } catch (const std::exception& e) {
    std::cerr << "egotwin: error: " << e.what() << "\n";
    return 1;
  }
}
