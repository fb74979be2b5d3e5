// For the tests that render: skipping, with the reason, where EGL gives no
// context, and one context for a test program's renderers (EGL builds only).
#pragma once

#include <gtest/gtest.h>

#include <string>

#include "render/egl_context.h"

namespace egotwin::test {

// Made at first use; lives until the program ends.
inline const render::EglContext& sharedEglContext() {
  static render::EglContext context;
  return context;
}

}  // namespace egotwin::test

#define EGOTWIN_REQUIRE_EGL()                                                                \
  do {                                                                                       \
    std::string egl_why_;                                                                    \
    if (!::egotwin::render::eglAvailable(&egl_why_)) GTEST_SKIP() << "EGL unavailable: " << egl_why_; \
  } while (0)
