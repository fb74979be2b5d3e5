// An offscreen OpenGL 3.3 core context through EGL, with no window system:
// the EGL device platform (a GPU, or Mesa's software device), else Mesa's
// surfaceless platform (llvmpipe). EGL's headers stay in the .cc.
//
// Ports: in  EglOptions (device index; EGOTWIN_EGL_DEVICE when unset);
//        out a current GL context and what it runs on (GL_RENDERER).
// Called by whoever owns a render::Renderer: one context per thread.
// Surfaceless contexts have no default framebuffer: render into FBOs.
#pragma once

#include <memory>
#include <stdexcept>
#include <string>

namespace egotwin::render {

// No EGL display, no GL 3.3 core context, or an EGL call that failed: the
// message says which, and what was tried.
class EglError : public std::runtime_error {
 public:
  using std::runtime_error::runtime_error;
};

struct EglOptions {
  // The EGL device to use (eglQueryDevicesEXT's order, not CUDA's). -1:
  // EGOTWIN_EGL_DEVICE if set, else the first device giving a GL 3.3 core
  // context, hardware before Mesa's software device, else surfaceless.
  int device = -1;
};

class EglContext {
 public:
  // Creates the context and makes it current. Throws EglError.
  explicit EglContext(const EglOptions& options = {});
  ~EglContext();
  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  // Makes the context current on the calling thread (a no-op when it is).
  void makeCurrent() const;

  const std::string& platform() const;  // "device 0 (software)", "surfaceless", ...
  const std::string& renderer() const;  // GL_RENDERER, e.g. "llvmpipe (LLVM 15.0.6, 256 bits)"
  const std::string& version() const;   // GL_VERSION
  bool software() const;                // Mesa's software rasterizer (llvmpipe, softpipe)

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// Whether a context can be made here, tried once per process and remembered.
// On false, `why` (if given) gets the EglError's message. Tests skip on it,
// the CLI explains with it.
bool eglAvailable(std::string* why = nullptr);

}  // namespace egotwin::render
