#include <EGL/egl.h>
#include <EGL/eglext.h>

#include <cstdio>
#include <cstdlib>
#include <mutex>
#include <stdexcept>
#include <string>

#include "renderer/gl/gl_api.h"
#include "renderer/gl/gl_context.h"

namespace yardstick {
namespace {

void* EglProcAddress(const char* name) { return reinterpret_cast<void*>(eglGetProcAddress(name)); }

[[noreturn]] void Fail(const std::string& what) {
  char code[16];
  std::snprintf(code, sizeof code, "0x%04X", static_cast<unsigned>(eglGetError()));
  throw std::runtime_error("EGL: " + what + " (EGL error " + code + ")");
}

// YARDSTICK_EGL_DEVICE: which EGL device to draw on (0 = the first, the default).
int RequestedDevice() {
  const char* text = std::getenv("YARDSTICK_EGL_DEVICE");
  if (text == nullptr || *text == '\0') return 0;
  char* end = nullptr;
  const long index = std::strtol(text, &end, 10);
  if (*end != '\0' || index < 0 || index > 63) {
    throw std::runtime_error(std::string("EGL: YARDSTICK_EGL_DEVICE = '") + text + "' is not a device index 0-63");
  }
  return static_cast<int>(index);
}

// One display for the process, initialised once and never terminated: eglTerminate would take
// the contexts of every other thread with it.
EGLDisplay ProcessDisplay() {
  static std::once_flag once;
  static EGLDisplay display = EGL_NO_DISPLAY;
  static std::string error;
  std::call_once(once, [] {
    try {
      const auto get_platform_display =
          reinterpret_cast<PFNEGLGETPLATFORMDISPLAYEXTPROC>(eglGetProcAddress("eglGetPlatformDisplayEXT"));
      const auto query_devices = reinterpret_cast<PFNEGLQUERYDEVICESEXTPROC>(eglGetProcAddress("eglQueryDevicesEXT"));
      if (get_platform_display == nullptr) Fail("no eglGetPlatformDisplayEXT (EGL_EXT_platform_base)");
      EGLDeviceEXT devices[64];
      EGLint count = 0;
      if (query_devices == nullptr || !query_devices(64, devices, &count)) count = 0;
      const int wanted = RequestedDevice();
      if (count > 0) {
        if (wanted >= count) {
          throw std::runtime_error("EGL: YARDSTICK_EGL_DEVICE = " + std::to_string(wanted) + ", but there are only " +
                                   std::to_string(count) + " EGL devices");
        }
        display = get_platform_display(EGL_PLATFORM_DEVICE_EXT, devices[wanted], nullptr);
      } else {
        display = get_platform_display(EGL_PLATFORM_SURFACELESS_MESA, EGL_DEFAULT_DISPLAY, nullptr);
      }
      if (display == EGL_NO_DISPLAY) Fail("no display on any EGL device nor on Mesa's surfaceless platform");
      EGLint major = 0, minor = 0;
      if (!eglInitialize(display, &major, &minor)) Fail("cannot initialise the display");
      if (!eglBindAPI(EGL_OPENGL_API)) Fail("no desktop OpenGL (eglBindAPI)");
    } catch (const std::exception& e) {
      display = EGL_NO_DISPLAY;
      error = e.what();
    }
  });
  if (display == EGL_NO_DISPLAY) throw std::runtime_error(error);
  return display;
}

class EglContext final : public GlContext {
 public:
  EglContext() : display_(ProcessDisplay()) {
    // eglBindAPI is per thread: each worker thread binds desktop GL before its context.
    if (!eglBindAPI(EGL_OPENGL_API)) Fail("no desktop OpenGL (eglBindAPI)");
    const EGLint attributes[] = {
        EGL_CONTEXT_MAJOR_VERSION,           4,       EGL_CONTEXT_MINOR_VERSION, 5, EGL_CONTEXT_OPENGL_PROFILE_MASK,
        EGL_CONTEXT_OPENGL_CORE_PROFILE_BIT, EGL_NONE};
    // No config and no surface (EGL_KHR_no_config_context, EGL_KHR_surfaceless_context):
    // everything is drawn into framebuffer objects.
    context_ = eglCreateContext(display_, EGL_NO_CONFIG_KHR, EGL_NO_CONTEXT, attributes);
    if (context_ == EGL_NO_CONTEXT) Fail("cannot create an OpenGL 4.5 core context");
    try {
      functions_ = LoadGlFunctions("EGL", EglProcAddress);
      MakeCurrent();
      const GLubyte* version = glGetString(GL_VERSION);
      if (version == nullptr) throw std::runtime_error("EGL: glGetString returned NULL");
      if (std::getenv("YARDSTICK_GL_INFO") != nullptr) {
        std::fprintf(stderr, "EGL (%s): %s, OpenGL %s\n", eglQueryString(display_, EGL_VENDOR),
                     glGetString(GL_RENDERER), version);
      }
    } catch (...) {
      eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
      eglDestroyContext(display_, context_);
      throw;
    }
  }

  ~EglContext() override {
    Release();
    // A context still current on another thread would only be marked for deletion, and freed
    // when that thread exits, after its renderer has gone: oneTBB's workers then aborted at
    // process exit with a corrupted heap (glvnd 1.6 + Mesa 22.3; render_cli_test's EGL run).
    // GlRenderer releases its context after every call, so none is current elsewhere here.
    eglDestroyContext(display_, context_);
    eglReleaseThread();
  }

  EglContext(const EglContext&) = delete;
  EglContext& operator=(const EglContext&) = delete;

  void MakeCurrent() override {
    if (!eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, context_)) Fail("cannot make the context current");
    SetCurrentGl(&functions_);
  }

  // Also frees the thread's EGL state (eglReleaseThread): a worker thread that still held some
  // when the process exited raced Mesa's own clean-up at exit, a double free (glvnd 1.6 +
  // Mesa 22.3). The next call on the thread starts it afresh, at no measurable cost.
  void Release() override {
    if (eglGetCurrentContext() == context_) eglMakeCurrent(display_, EGL_NO_SURFACE, EGL_NO_SURFACE, EGL_NO_CONTEXT);
    if (CurrentGlIfAny() == &functions_) SetCurrentGl(nullptr);
    eglReleaseThread();
  }

  const char* backend() const override { return "EGL"; }

 private:
  EGLDisplay display_;
  EGLContext context_ = EGL_NO_CONTEXT;
  GlFunctions functions_;
};

}  // namespace

std::unique_ptr<GlContext> MakeEglContext() { return std::make_unique<EglContext>(); }

}  // namespace yardstick
