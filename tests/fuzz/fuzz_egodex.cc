// EgoDex HDF5 files (replay/log/egodex_importer.cc) through libhdf5, read
// in this process (reader_timeout_s 0) so that libFuzzer sees HDF5's
// coverage; scripts/fuzz.sh runs it in libFuzzer's fork mode, which goes on
// past the inputs that hang HDF5 (the product reads EgoDex in a child
// process it stops: replay/log/isolated_read.h).
#include <exception>

#include "replay/log/log_input.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string path = egotwin::fuzz::writeInput("episode.hdf5", data, size);
  try {
    egotwin::replay::ImportOptions options;
    options.reader_timeout_s = 0;
    (void)egotwin::replay::openLog(path, "egodex", options);
  } catch (const std::exception&) {
  }
  return 0;
}
