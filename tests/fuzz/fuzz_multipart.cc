// Job uploads: multipart/form-data bodies (replay/server/http_parse.h). The
// input's first line is the Content-Type, the rest the body.
#include <exception>

#include "replay/server/http_parse.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string in = egotwin::fuzz::asString(data, size);
  const auto nl = in.find('\n');
  const std::string type = in.substr(0, nl), body = nl == std::string::npos ? "" : in.substr(nl + 1);
  try {
    (void)egotwin::replay::formParts(type, body);
  } catch (const std::exception&) {
  }
  return 0;
}
