// URDF files (twin/urdf_loader.h), read from memory; mesh files they name
// may be missing (loaded without that geometry).
#include <exception>

#include "tests/fuzz/fuzz_support.h"
#include "twin/urdf_loader.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  egotwin::twin::UrdfOptions options;
  options.allow_missing_meshes = true;
  try {
    (void)egotwin::twin::parseUrdf(egotwin::fuzz::asString(data, size), egotwin::fuzz::scratchDir() + "/robot.urdf",
                                   options);
  } catch (const std::exception&) {
  }
  return 0;
}
