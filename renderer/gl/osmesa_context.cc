// gl_api.h first: it needs GL's prototypes, which <GL/osmesa.h> would include without.
#include "renderer/gl/gl_api.h"

#include <GL/osmesa.h>

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <vector>

#include "renderer/gl/gl_context.h"

namespace yardstick {
namespace {

void* OsmesaProcAddress(const char* name) { return reinterpret_cast<void*>(OSMesaGetProcAddress(name)); }

class OsmesaContext final : public GlContext {
 public:
  OsmesaContext() {
    // Core profile 4.5: the compatibility profile of llvmpipe stops at 3.1 and lacks
    // glClipControl, which the reversed-Z depth buffer needs.
    const int attributes[] = {OSMESA_FORMAT,
                              OSMESA_RGBA,
                              OSMESA_DEPTH_BITS,
                              0,
                              OSMESA_STENCIL_BITS,
                              0,
                              OSMESA_ACCUM_BITS,
                              0,
                              OSMESA_PROFILE,
                              OSMESA_CORE_PROFILE,
                              OSMESA_CONTEXT_MAJOR_VERSION,
                              4,
                              OSMESA_CONTEXT_MINOR_VERSION,
                              5,
                              0};
    context_ = OSMesaCreateContextAttribs(attributes, nullptr);
    if (context_ == nullptr) throw std::runtime_error("OSMesa: cannot create an OpenGL 4.5 core context");
    try {
      functions_ = LoadGlFunctions("OSMesa", OsmesaProcAddress);
      MakeCurrent();
    } catch (...) {
      OSMesaDestroyContext(context_);
      throw;
    }
    const GLubyte* version = glGetString(GL_VERSION);
    if (version == nullptr) {
      OSMesaDestroyContext(context_);
      throw std::runtime_error("OSMesa: glGetString returned NULL");
    }
    // Diagnostics for performance reports: llvmpipe and softpipe differ by an order of magnitude.
    if (std::getenv("YARDSTICK_GL_INFO") != nullptr) {
      std::fprintf(stderr, "OSMesa: %s, OpenGL %s\n", glGetString(GL_RENDERER), version);
    }
  }

  ~OsmesaContext() override {
    if (CurrentGlIfAny() == &functions_) SetCurrentGl(nullptr);
    OSMesaDestroyContext(context_);
  }

  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void MakeCurrent() override {
    // The context's own buffer is a 1x1 placeholder: everything is drawn into framebuffer objects.
    if (!OSMesaMakeCurrent(context_, placeholder_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
      throw std::runtime_error("OSMesa: cannot make the context current");
    }
    SetCurrentGl(&functions_);
  }

  // OSMesa keeps no per-thread state to free at a thread's exit, and a context current on one
  // thread may be destroyed on another (the render pipeline has always done so): the context
  // stays current, only this thread's table goes.
  void Release() override {
    if (CurrentGlIfAny() == &functions_) SetCurrentGl(nullptr);
  }

  const char* backend() const override { return "OSMesa"; }

 private:
  OSMesaContext context_ = nullptr;
  GlFunctions functions_;
  std::vector<unsigned char> placeholder_ = std::vector<unsigned char>(4);
};

}  // namespace

std::unique_ptr<GlContext> MakeOsmesaContext() { return std::make_unique<OsmesaContext>(); }

}  // namespace yardstick
