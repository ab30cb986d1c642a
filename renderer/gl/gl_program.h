#pragma once

#include <string>

#include "renderer/gl/gl_api.h"

namespace yardstick {

// Compiles and links a vertex + fragment shader pair. Throws std::runtime_error with the GLSL
// log naming `name`: a shader that fails here is a bug, never bad input.
GLuint LinkProgram(const std::string& name, const std::string& vertex_source, const std::string& fragment_source);

// glGetUniformLocation that throws when the uniform is missing (optimised out or misspelt),
// so a typo fails loudly instead of leaving a uniform silently unset.
GLint UniformLocation(GLuint program, const char* uniform);

}  // namespace yardstick
