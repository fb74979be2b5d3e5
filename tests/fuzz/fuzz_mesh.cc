// Mesh files (twin/mesh.h): the first byte picks the extension (OBJ, read
// by our own reader where it is plain, or STL through assimp), the rest is the file.
#include <exception>

#include "tests/fuzz/fuzz_support.h"
#include "twin/mesh.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const char* name = data[0] % 2 == 0 ? "mesh.obj" : "mesh.stl";
  const std::string path = egotwin::fuzz::writeInput(name, data + 1, size - 1);
  try {
    (void)egotwin::twin::loadMesh(path, Eigen::Vector3d::Ones());
  } catch (const std::exception&) {
  }
  return 0;
}
