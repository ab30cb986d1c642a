#include "renderer/gl/osmesa_context.h"

#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include <GL/osmesa.h>

namespace yardstick {

OsmesaContext::OsmesaContext() {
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
  MakeCurrent();
  const GLubyte* version = glGetString(GL_VERSION);
  if (version == nullptr) {
    OSMesaDestroyContext(context_);
    throw std::runtime_error("OSMesa: glGetString returned NULL (is libGL linked into this program?)");
  }
  // Diagnostics for performance reports: llvmpipe and softpipe differ by an order of magnitude.
  if (std::getenv("YARDSTICK_GL_INFO") != nullptr) {
    std::fprintf(stderr, "OSMesa: %s, OpenGL %s\n", glGetString(GL_RENDERER), version);
  }
}

OsmesaContext::~OsmesaContext() {
  if (context_ != nullptr) OSMesaDestroyContext(context_);
}

void OsmesaContext::MakeCurrent() {
  if (!OSMesaMakeCurrent(context_, placeholder_.data(), GL_UNSIGNED_BYTE, 1, 1)) {
    throw std::runtime_error("OSMesa: cannot make the context current");
  }
}

void* OsmesaContext::GetProcAddress(const char* name) {
  void* function = reinterpret_cast<void*>(OSMesaGetProcAddress(name));
  if (function == nullptr) throw std::runtime_error(std::string("OSMesa: no entry point ") + name);
  return function;
}

}  // namespace yardstick
