#pragma once

#include <memory>

namespace yardstick {

// An OpenGL 4.5 core-profile context for offscreen rendering: drawing goes to framebuffer
// objects, so a context needs no window or surface. A context is current on one thread at a
// time: call MakeCurrent() on the thread that is about to issue GL calls; it also makes this
// context's entry points those that renderer/gl's gl* calls reach (gl_api.h).
class GlContext {
 public:
  virtual ~GlContext() = default;
  virtual void MakeCurrent() = 0;
  // Undoes MakeCurrent on the calling thread, so that the context may next be used, or
  // destroyed, on any thread.
  virtual void Release() = 0;
  // "OSMesa" or "EGL", for messages.
  virtual const char* backend() const = 0;
};

// Makes a context current for one call and releases it afterwards, so a renderer can be used
// and destroyed on any thread (the render pipeline destroys those its release pass misses on
// the main thread; an EGL context left current on a worker corrupted the heap at its exit).
class CurrentForCall {
 public:
  explicit CurrentForCall(GlContext& context) : context_(context) { context_.MakeCurrent(); }
  ~CurrentForCall() { context_.Release(); }
  CurrentForCall(const CurrentForCall&) = delete;
  CurrentForCall& operator=(const CurrentForCall&) = delete;

 private:
  GlContext& context_;
};

// OSMesa: Mesa's llvmpipe rasteriser on the CPU. Throws std::runtime_error when OSMesa cannot
// make a 4.5 core context.
std::unique_ptr<GlContext> MakeOsmesaContext();

// EGL without a display server: the first EGL device (EGL_EXT_platform_device: a GPU where a
// driver has one, else Mesa's software device on llvmpipe), or YARDSTICK_EGL_DEVICE=N's, else
// Mesa's surfaceless platform. Throws std::runtime_error naming what failed.
std::unique_ptr<GlContext> MakeEglContext();

}  // namespace yardstick
