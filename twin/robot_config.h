// Robot configs (YAML): a base URDF, subtrees removed, hands mounted on
// flange links, cameras and frames declared. docs/robot-config.md has the
// schema; assets/robots/ holds the presets.
//
// Ports: in  a config file or a preset name, a ModelPath;
//        out RobotDescription (compile() it for a RobotModel);
//        throws ModelError naming file, line and field.
// Called by every command that takes --robot.
#pragma once

#include <optional>
#include <string>
#include <vector>

#include "twin/robot_description.h"
#include "twin/urdf_loader.h"

namespace egotwin::twin {

// Which models a config loads where it names one per source: the project's
// embedded models in assets/models/, or the vendor files on the model path.
enum class ModelSource { kEmbedded, kVendor };
const char* toString(ModelSource source);
// "embedded" or "vendor"; throws std::invalid_argument naming the valid ones.
ModelSource parseModelSource(const std::string& text);

struct RobotConfigOptions {
  UrdfOptions urdf;
  std::string presets_dir;  // folder of NAME.yaml presets (assets/robots)
  // Overrides the config's `model_source` key (default: embedded).
  std::optional<ModelSource> model_source;
};

// `name_or_path`: a preset name (`r1pro_tesollo`) or a path to a YAML file.
std::string resolveRobotConfig(const std::string& name_or_path, const std::string& presets_dir);
std::vector<std::string> listPresets(const std::string& presets_dir);

RobotDescription loadRobotConfig(const std::string& path, const RobotConfigOptions& options);

}  // namespace egotwin::twin
