// Task scenes (twin/task_scene.h): YAML with objects, poses and meshes
// (the bundled scenes' meshes/ beside it).
#include <exception>

#include "tests/fuzz/fuzz_support.h"
#include "twin/task_scene.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  egotwin::fuzz::linkAssets(EGOTWIN_FUZZ_ASSETS);
  const std::string path = egotwin::fuzz::writeInput("scene.yaml", data, size);
  try {
    (void)egotwin::twin::loadTaskScene(path);
  } catch (const std::exception&) {
  }
  return 0;
}
