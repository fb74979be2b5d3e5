// Logs in every text and array format (replay/log/log_input.h): the first
// byte picks the format and extension, the rest is the file, opened as
// `egotwin replay --from FORMAT FILE` opens it. EgoDex HDF5 has a target of
// its own (fuzz_egodex), so that HDF5 library findings stay apart.
#include <exception>

#include "replay/log/log_input.h"
#include "tests/fuzz/fuzz_support.h"

namespace {

struct Kind {
  const char* file;
  const char* from;  // "" : by extension and first line
};
constexpr Kind kKinds[] = {
    {"log.jsonl", ""},           {"log.csv", ""},           {"left.csv", "manus-csv"},
    {"right.csv", "keypoints-csv"}, {"left.npy", "npy"},     {"left.npz", "npy"},
    {"log.csv", "pose-csv"},     {"hands.csv", "aria-mps"},
};

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const Kind& k = kKinds[data[0] % (sizeof kKinds / sizeof kKinds[0])];
  const std::string path = egotwin::fuzz::writeInput(k.file, data + 1, size - 1);
  egotwin::replay::ImportOptions options;
  options.fps = 30;
  try {
    (void)egotwin::replay::openLog(path, k.from, options);
  } catch (const std::exception&) {
  }
  return 0;
}
