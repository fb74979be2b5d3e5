// The Python that holds pyarrow and HF `datasets`, for tests that read our
// files with them: $EGOTWIN_PYTHON, else the CMake cache's EGOTWIN_PYTHON
// (compiled in as EGOTWIN_PYTHON_DEFAULT). The tests skip, saying why, where
// neither names one that imports both.
#pragma once

#include <string>

#include "tests/support/test_support.h"

namespace egotwin::test {

struct ReadersPython {
  std::string python;       // the interpreter, when usable
  std::string unavailable;  // else why not
};

inline const ReadersPython& readersPython() {
  static const ReadersPython found = []() -> ReadersPython {
    const char* env = std::getenv("EGOTWIN_PYTHON");
#ifdef EGOTWIN_PYTHON_DEFAULT
    std::string python = env && *env ? env : EGOTWIN_PYTHON_DEFAULT;
#else
    std::string python = env && *env ? env : "";
#endif
    if (python.empty())
      return {"", "EGOTWIN_PYTHON is not set (environment or CMake cache): name a python with pyarrow and "
                  "datasets, e.g. python3 -m venv V && V/bin/pip install pyarrow 'datasets>=4.8,<5'"};
    std::string out;
    if (run("'" + python + "' -c 'import pyarrow.parquet, datasets'", out) != 0)
      return {"", "EGOTWIN_PYTHON=" + python + " cannot import pyarrow and datasets: " + out};
    return {python, ""};
  }();
  return found;
}

}  // namespace egotwin::test

#define EGOTWIN_REQUIRE_READERS_PYTHON()                                                                   \
  do {                                                                                                     \
    if (::egotwin::test::readersPython().python.empty()) GTEST_SKIP() << ::egotwin::test::readersPython().unavailable; \
  } while (0)
