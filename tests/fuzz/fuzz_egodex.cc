// EgoDex HDF5 files (replay/log/egodex_importer.cc) through libhdf5.
#include <exception>

#include "replay/log/log_input.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = egotwin::fuzz::writeInput("episode.hdf5", data, size);
  try {
    (void)egotwin::replay::openLog(path, "egodex", {});
  } catch (const std::exception&) {
  }
  return 0;
}
