#include "render/egl_context.h"

#include <EGL/egl.h>
#include <EGL/eglext.h>
#define GL_GLEXT_PROTOTYPES 1
#include <GL/gl.h>

#include <cstdlib>
#include <cstring>
#include <mutex>
#include <vector>

namespace egotwin::render {

namespace {

bool hasExtension(const char* list, const char* name) {
  if (!list) return false;
  const std::size_t n = std::strlen(name);
  for (const char* p = list; (p = std::strstr(p, name)); p += n)
    if ((p == list || p[-1] == ' ') && (p[n] == ' ' || p[n] == '\0')) return true;
  return false;
}

std::string eglErrorName(EGLint e) {
  switch (e) {
    case EGL_SUCCESS: return "EGL_SUCCESS";
    case EGL_NOT_INITIALIZED: return "EGL_NOT_INITIALIZED";
    case EGL_BAD_ACCESS: return "EGL_BAD_ACCESS";
    case EGL_BAD_ALLOC: return "EGL_BAD_ALLOC";
    case EGL_BAD_ATTRIBUTE: return "EGL_BAD_ATTRIBUTE";
    case EGL_BAD_CONFIG: return "EGL_BAD_CONFIG";
    case EGL_BAD_CONTEXT: return "EGL_BAD_CONTEXT";
    case EGL_BAD_DISPLAY: return "EGL_BAD_DISPLAY";
    case EGL_BAD_MATCH: return "EGL_BAD_MATCH";
    case EGL_BAD_PARAMETER: return "EGL_BAD_PARAMETER";
    default: return "EGL error " + std::to_string(e);
  }
}

// A display that gave a GL 3.3 core context, current on this thread.
struct Made {
  EGLDisplay display = EGL_NO_DISPLAY;
  EGLContext context = EGL_NO_CONTEXT;
};

// Initialises `display` and makes a current GL 3.3 core context on it, or
// says why not (and terminates the display).
bool makeContext(EGLDisplay display, Made& made, std::string& why) {
  if (display == EGL_NO_DISPLAY) {
    why = "no display (" + eglErrorName(eglGetError()) + ")";
    return false;
  }
  EGLint major = 0, minor = 0;
  if (!eglInitialize(display, &major, &minor)) {
    why = "eglInitialize failed (" + eglErrorName(eglGetError()) + ")";
    return false;
  }
  auto fail = [&](const std::string& what) {
    why = what;
    eglTerminate(display);
    return false;
  };
  if (!hasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_surfaceless_context"))
    return fail("no EGL_KHR_surfaceless_context");
  if (!eglBindAPI(EGL_OPENGL_API)) return fail("no desktop OpenGL API (eglBindAPI)");
  // Surfaceless: the surface type does not matter; EGL_DONT_CARE keeps
  // eglChooseConfig from asking for window surfaces.
  const EGLint config_attribs[] = {EGL_SURFACE_TYPE, EGL_DONT_CARE, EGL_RENDERABLE_TYPE, EGL_OPENGL_BIT,
                                   EGL_RED_SIZE, 8, EGL_GREEN_SIZE, 8, EGL_BLUE_SIZE, 8, EGL_NONE};
  EGLConfig config = nullptr;
  EGLint count = 0;
  if (!eglChooseConfig(display, config_attribs, &config, 1, &count) || count < 1) {
    // Some drivers expose only config-less contexts.
    if (!hasExtension(eglQueryString(display, EGL_EXTENSIONS), "EGL_KHR_no_config_context"))
      return fail("no EGL config with desktop OpenGL");
    config = EGL_NO_CONFIG_KHR;
  }
  const EGLint context_attribs[] = {EGL_CONTEXT_MAJOR_VERSION, 3, EGL_CONTEXT_MINOR_VERSION, 3,
                                    EGL_CONTEXT_OPENGL_PROFILE_MASK, EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT,
                                    EGL_NONE};
  EGLContext context = eglCreateContext(display, config, EGL_NO_CONTEXT, context_attribs);
  if (context == EGL_NO_CONTEXT)
    return fail("no OpenGL 3.3 core context (" + eglErrorName(eglGetError()) + ")");
  if (!eglMakeCurrent(display, EGL_NO_SURFACE, EGL_NO_SURFACE, context)) {
    eglDestroyContext(display, context);
    return fail("eglMakeCurrent failed (" + eglErrorName(eglGetError()) + ")");
  }
  made.display = display;
  made.context = context;
  return true;
}

}  // namespace

struct EglContext::Impl {
  Made made;
  std::string platform, renderer, version;
  bool software = false;
};

EglContext::EglContext(const EglOptions& options) : impl_(std::make_unique<Impl>()) {
  int wanted = options.device;
  if (wanted < 0)
    if (const char* env = std::getenv("EGOTWIN_EGL_DEVICE"); env && *env) {
      char* end = nullptr;
      const long v = std::strtol(env, &end, 10);
      if (*end != '\0' || v < 0) throw EglError(std::string("EGOTWIN_EGL_DEVICE='") + env + "': expected a device index (0, 1, ...)");
      wanted = static_cast<int>(v);
    }

  const char* client = eglQueryString(EGL_NO_DISPLAY, EGL_EXTENSIONS);
  if (!client) throw EglError("EGL has no client extensions: libEGL is too old or missing (install libegl1 and libegl-mesa0)");
  std::string tried;
  auto getPlatformDisplay = reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(
      eglGetProcAddress("eglGetPlatformDisplayEXT"));

  // The device platform: every device, hardware first.
  auto queryDevices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
  auto queryDeviceString =
      reinterpret_cast<PFNEGLQUERYDEVICESTRINGEXTPROC>(eglGetProcAddress("eglQueryDeviceStringEXT"));
  if (getPlatformDisplay && queryDevices && hasExtension(client, "EGL_EXT_platform_device")) {
    EGLint n = 0;
    std::vector<EGLDeviceEXT> devices(16);
    queryDevices(static_cast<EGLint>(devices.size()), devices.data(), &n);
    devices.resize(std::max<EGLint>(n, 0));
    if (wanted >= static_cast<int>(devices.size()))
      throw EglError("EGL device " + std::to_string(wanted) + " asked for (EGOTWIN_EGL_DEVICE or options), but " +
                     std::to_string(devices.size()) + " found");
    auto isSoftware = [&](int i) {
      const char* ext = queryDeviceString ? queryDeviceString(devices[i], EGL_EXTENSIONS) : nullptr;
      return hasExtension(ext, "EGL_MESA_device_software");
    };
    std::vector<int> order;
    if (wanted >= 0) {
      order.push_back(wanted);
    } else {
      for (int pass = 0; pass < 2; ++pass)
        for (int i = 0; i < static_cast<int>(devices.size()); ++i)
          if (isSoftware(i) == (pass == 1)) order.push_back(i);
    }
    for (int i : order) {
      std::string why;
      EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_DEVICE_EXT, devices[i], nullptr);
      if (makeContext(d, impl_->made, why)) {
        impl_->platform = "device " + std::to_string(i) + (isSoftware(i) ? " (software)" : "");
        break;
      }
      tried += "device " + std::to_string(i) + ": " + why + "; ";
    }
    if (wanted >= 0 && impl_->made.context == EGL_NO_CONTEXT)
      throw EglError("EGL device " + std::to_string(wanted) + " gave no context: " + tried);
  } else {
    tried += "no EGL_EXT_platform_device; ";
  }
  // Mesa's surfaceless platform (llvmpipe).
  if (impl_->made.context == EGL_NO_CONTEXT) {
    if (getPlatformDisplay && hasExtension(client, "EGL_MESA_platform_surfaceless")) {
      std::string why;
      EGLDisplay d = getPlatformDisplay(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      if (makeContext(d, impl_->made, why))
        impl_->platform = "surfaceless";
      else
        tried += "surfaceless: " + why + "; ";
    } else {
      tried += "no EGL_MESA_platform_surfaceless; ";
    }
  }
  if (impl_->made.context == EGL_NO_CONTEXT)
    throw EglError("no offscreen OpenGL 3.3 core context through EGL (" + tried +
                   "install libegl-mesa0 and libgl1-mesa-dri for Mesa's llvmpipe)");
  auto str = [](GLenum name) {
    const auto* s = reinterpret_cast<const char*>(glGetString(name));
    return std::string(s ? s : "");
  };
  impl_->renderer = str(GL_RENDERER);
  impl_->version = str(GL_VERSION);
  impl_->software = impl_->renderer.find("llvmpipe") != std::string::npos ||
                    impl_->renderer.find("softpipe") != std::string::npos;
}

EglContext::~EglContext() {
  if (impl_->made.context != EGL_NO_CONTEXT) {
    if (eglGetCurrentContext() == impl_->made.context)
      eglMakeCurrent(impl_->made.display, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    eglDestroyContext(impl_->made.display, impl_->made.context);
  }
  // The display is left initialised: EGL displays are shared per process,
  // and terminating one would pull it from under other contexts on it.
}

void EglContext::makeCurrent() const {
  if (eglGetCurrentContext() == impl_->made.context) return;
  if (!eglMakeCurrent(impl_->made.display, EGL_NO_SURFACE, EGL_NO_SURFACE, impl_->made.context))
    throw EglError("eglMakeCurrent failed (" + eglErrorName(eglGetError()) + ")");
}

const std::string& EglContext::platform() const { return impl_->platform; }
const std::string& EglContext::renderer() const { return impl_->renderer; }
const std::string& EglContext::version() const { return impl_->version; }
bool EglContext::software() const { return impl_->software; }

bool eglAvailable(std::string* why) {
  static std::once_flag once;
  static bool available = false;
  static std::string message;
  std::call_once(once, [] {
    try {
      EglContext context;
      available = true;
    } catch (const EglError& e) {
      message = e.what();
    }
  });
  if (!available && why) *why = message;
  return available;
}

}  // namespace egotwin::render
