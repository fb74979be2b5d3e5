// The front door's request-head parser (replay/server/http_parse.h).
#include "replay/server/http_parse.h"
#include "tests/fuzz/fuzz_support.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  egotwin::replay::RequestHead head;
  if (egotwin::replay::parseRequestHead(egotwin::fuzz::asString(data, size), head)) {
    // What the door reads of a parsed head.
    (void)head.find("content-length");
    (void)head.find("upgrade");
  }
  return 0;
}
