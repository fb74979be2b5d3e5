// Hand maps (retarget/hand_map.h): YAML, checked field by field.
#include <exception>

#include "retarget/hand_map.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = egotwin::fuzz::writeInput("map.yaml", data, size);
  try {
    (void)egotwin::retarget::loadHandMap(path);
  } catch (const std::exception&) {
  }
  return 0;
}
