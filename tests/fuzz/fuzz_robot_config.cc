// Robot configs (twin/robot_config.h): YAML naming models relative to the
// config, written where the bundled models are reached as the presets
// reach them (../models).
#include <exception>

#include "tests/fuzz/fuzz_support.h"
#include "twin/robot_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  egotwin::fuzz::linkAssets(EGOTWIN_FUZZ_ASSETS);
  const std::string path = egotwin::fuzz::writeInput("robots/robot.yaml", data, size);
  egotwin::twin::RobotConfigOptions options;
  options.presets_dir = EGOTWIN_FUZZ_ASSETS "/robots";
  options.urdf.allow_missing_meshes = true;
  try {
    (void)egotwin::twin::loadRobotConfig(path, options);
  } catch (const std::exception&) {
  }
  return 0;
}
