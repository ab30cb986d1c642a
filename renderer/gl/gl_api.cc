#include "renderer/gl/gl_api.h"

#include <stdexcept>
#include <string>

namespace yardstick {
namespace {

thread_local const GlFunctions* current_gl = nullptr;

}  // namespace

GlFunctions LoadGlFunctions(const char* backend, void* (*get_proc_address)(const char*)) {
  GlFunctions functions;
#define YARDSTICK_GL_LOAD(name)                                                                         \
  functions.name = reinterpret_cast<decltype(functions.name)>(get_proc_address("gl" #name));            \
  if (functions.name == nullptr) {                                                                      \
    throw std::runtime_error(std::string(backend) + ": the OpenGL driver has no entry point gl" #name); \
  }
  YARDSTICK_GL_FUNCTIONS(YARDSTICK_GL_LOAD)
#undef YARDSTICK_GL_LOAD
  return functions;
}

const GlFunctions& CurrentGl() {
  if (current_gl == nullptr) throw std::logic_error("renderer/gl: a GL call with no context current on this thread");
  return *current_gl;
}

const GlFunctions* CurrentGlIfAny() { return current_gl; }

void SetCurrentGl(const GlFunctions* functions) { current_gl = functions; }

}  // namespace yardstick
