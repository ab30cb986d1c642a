#pragma once

#include <vector>

// Forward declaration of OSMesa's opaque context handle, so this header needs no GL headers.
struct osmesa_context;

namespace yardstick {

// An OSMesa (llvmpipe) OpenGL 4.5 core-profile context. Rendering goes to framebuffer objects,
// so the context's own buffer is a 1x1 placeholder. OSMesa's current context is per thread:
// call MakeCurrent() on the thread that is about to issue GL calls.
class OsmesaContext {
 public:
  // Throws std::runtime_error when OSMesa cannot make a 4.5 core context.
  OsmesaContext();
  ~OsmesaContext();
  OsmesaContext(const OsmesaContext&) = delete;
  OsmesaContext& operator=(const OsmesaContext&) = delete;

  void MakeCurrent();

  // An entry point OSMesa implements but does not export (e.g. glClipControl); throws when
  // the driver lacks it.
  static void* GetProcAddress(const char* name);

 private:
  osmesa_context* context_ = nullptr;
  std::vector<unsigned char> placeholder_ = std::vector<unsigned char>(4);
};

}  // namespace yardstick
