#include "replay/cli/cli_options.h"

namespace egotwin::cli {

void addModelSourceOption(CLI::App* cmd, std::optional<twin::ModelSource>& source) {
  addChoiceOption<twin::ModelSource>(
      cmd, "--model-source", source,
      "embedded (the models in assets/models, the default) or vendor (the vendor URDFs, found on the model path); "
      "overrides the robot config's model_source");
}

void addModelOptions(CLI::App* cmd, replay::RobotRequest& r) {
  cmd->add_option("--model-path", r.model_path,
                  "folder searched for package:// files (repeatable; after it EGOTWIN_MODEL_PATH, "
                  "ROS_PACKAGE_PATH, and the folders beside the URDF)");
  cmd->add_flag("--allow-missing-meshes", r.allow_missing_meshes,
                "load links whose mesh files are missing without that geometry, with a warning");
  addModelSourceOption(cmd, r.model_source);
}

void addRobotOptions(CLI::App* cmd, replay::RobotRequest& r) {
  auto* robot = cmd->add_option("--robot", r.robot, "preset name (r1pro_tesollo, r1pro_inspire) or robot config file");
  auto* urdf = cmd->add_option("--urdf", r.urdf, "a bare URDF file");
  robot->excludes(urdf);
  addModelOptions(cmd, r);
}

}  // namespace egotwin::cli
