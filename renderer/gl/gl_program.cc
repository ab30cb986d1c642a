#include "renderer/gl/gl_program.h"

#include "renderer/gl/gl_api.h"

#include <stdexcept>
#include <vector>

namespace yardstick {
namespace {

std::string ShaderLog(GLuint shader) {
  GLint length = 0;
  glGetShaderiv(shader, GL_INFO_LOG_LENGTH, &length);
  std::vector<char> log(static_cast<size_t>(length) + 1, '\0');
  glGetShaderInfoLog(shader, length, nullptr, log.data());
  return log.data();
}

GLuint Compile(const std::string& name, GLenum type, const std::string& source) {
  const GLuint shader = glCreateShader(type);
  const char* text = source.c_str();
  glShaderSource(shader, 1, &text, nullptr);
  glCompileShader(shader);
  GLint ok = GL_FALSE;
  glGetShaderiv(shader, GL_COMPILE_STATUS, &ok);
  if (ok != GL_TRUE) {
    const std::string log = ShaderLog(shader);
    glDeleteShader(shader);
    throw std::runtime_error("GLSL compile error in " + name +
                             (type == GL_VERTEX_SHADER ? " (vertex)" : " (fragment)") + ": " + log);
  }
  return shader;
}

}  // namespace

GLuint LinkProgram(const std::string& name, const std::string& vertex_source, const std::string& fragment_source) {
  const GLuint vs = Compile(name, GL_VERTEX_SHADER, vertex_source);
  const GLuint fs = Compile(name, GL_FRAGMENT_SHADER, fragment_source);
  const GLuint program = glCreateProgram();
  glAttachShader(program, vs);
  glAttachShader(program, fs);
  glLinkProgram(program);
  glDeleteShader(vs);
  glDeleteShader(fs);
  GLint ok = GL_FALSE;
  glGetProgramiv(program, GL_LINK_STATUS, &ok);
  if (ok != GL_TRUE) {
    GLint length = 0;
    glGetProgramiv(program, GL_INFO_LOG_LENGTH, &length);
    std::vector<char> log(static_cast<size_t>(length) + 1, '\0');
    glGetProgramInfoLog(program, length, nullptr, log.data());
    glDeleteProgram(program);
    throw std::runtime_error("GLSL link error in " + name + ": " + log.data());
  }
  return program;
}

GLint UniformLocation(GLuint program, const char* uniform) {
  const GLint location = glGetUniformLocation(program, uniform);
  if (location < 0) throw std::runtime_error(std::string("GLSL uniform '") + uniform + "' not found");
  return location;
}

}  // namespace yardstick
