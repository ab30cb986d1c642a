#pragma once

// The OpenGL entry points the renderer calls, looked up per backend as a loader such as glad
// does: OSMesa and EGL each hand out their own (OSMesaGetProcAddress, eglGetProcAddress), and a
// process may hold contexts of both. Every gl* call in renderer/gl goes through the table of the
// context current on the calling thread (GlContext::MakeCurrent sets it), so the library links
// to no GL symbol and never meets libGL's (glGetString returning NULL). A function missing
// from YARDSTICK_GL_FUNCTIONS fails the gl_symbols check (tests/renderer_gl/CMakeLists.txt).
// Include this header instead of <GL/gl.h>, and only in renderer/gl.

#ifndef GL_GLEXT_PROTOTYPES
#define GL_GLEXT_PROTOTYPES  // declarations for decltype below; nothing calls or links them
#endif
#include <GL/gl.h>
#include <GL/glext.h>

#define YARDSTICK_GL_FUNCTIONS(X) \
  X(ActiveTexture)                \
  X(AttachShader)                 \
  X(BindBuffer)                   \
  X(BindFramebuffer)              \
  X(BindRenderbuffer)             \
  X(BindTexture)                  \
  X(BindVertexArray)              \
  X(BufferData)                   \
  X(CheckFramebufferStatus)       \
  X(Clear)                        \
  X(ClearBufferfv)                \
  X(ClearBufferuiv)               \
  X(ClearDepth)                   \
  X(ClipControl)                  \
  X(CompileShader)                \
  X(CreateProgram)                \
  X(CreateShader)                 \
  X(CullFace)                     \
  X(DeleteBuffers)                \
  X(DeleteFramebuffers)           \
  X(DeleteProgram)                \
  X(DeleteRenderbuffers)          \
  X(DeleteShader)                 \
  X(DeleteTextures)               \
  X(DeleteVertexArrays)           \
  X(DepthFunc)                    \
  X(DepthMask)                    \
  X(Disable)                      \
  X(DrawBuffer)                   \
  X(DrawBuffers)                  \
  X(DrawElements)                 \
  X(Enable)                       \
  X(EnableVertexAttribArray)      \
  X(Finish)                       \
  X(FramebufferRenderbuffer)      \
  X(FramebufferTexture2D)         \
  X(FrontFace)                    \
  X(GenBuffers)                   \
  X(GenFramebuffers)              \
  X(GenRenderbuffers)             \
  X(GenTextures)                  \
  X(GenVertexArrays)              \
  X(GetError)                     \
  X(GetFloatv)                    \
  X(GetIntegerv)                  \
  X(GetProgramInfoLog)            \
  X(GetProgramiv)                 \
  X(GetShaderInfoLog)             \
  X(GetShaderiv)                  \
  X(GetString)                    \
  X(GetStringi)                   \
  X(GetUniformLocation)           \
  X(LinkProgram)                  \
  X(PixelStorei)                  \
  X(PolygonOffset)                \
  X(ReadBuffer)                   \
  X(ReadPixels)                   \
  X(RenderbufferStorage)          \
  X(Scissor)                      \
  X(ShaderSource)                 \
  X(TexParameterf)                \
  X(TexParameteri)                \
  X(TexStorage2D)                 \
  X(TexSubImage2D)                \
  X(Uniform1f)                    \
  X(Uniform1i)                    \
  X(Uniform1ui)                   \
  X(Uniform2f)                    \
  X(Uniform3f)                    \
  X(Uniform4f)                    \
  X(UniformMatrix3fv)             \
  X(UniformMatrix4fv)             \
  X(UseProgram)                   \
  X(VertexAttribPointer)          \
  X(Viewport)

namespace yardstick {

struct GlFunctions {
#define YARDSTICK_GL_MEMBER(name) decltype(&::gl##name) name = nullptr;
  YARDSTICK_GL_FUNCTIONS(YARDSTICK_GL_MEMBER)
#undef YARDSTICK_GL_MEMBER
};

// Every entry through `get_proc_address` ("glClear" -> its function); throws std::runtime_error
// naming the backend and the first entry point it lacks.
GlFunctions LoadGlFunctions(const char* backend, void* (*get_proc_address)(const char*));

// The table of the context current on this thread; throws std::logic_error when there is none.
const GlFunctions& CurrentGl();
// The table current on this thread, or nullptr.
const GlFunctions* CurrentGlIfAny();
// Called by GlContext::MakeCurrent (nullptr when a context goes).
void SetCurrentGl(const GlFunctions* functions);

}  // namespace yardstick

#define glActiveTexture (::yardstick::CurrentGl().ActiveTexture)
#define glAttachShader (::yardstick::CurrentGl().AttachShader)
#define glBindBuffer (::yardstick::CurrentGl().BindBuffer)
#define glBindFramebuffer (::yardstick::CurrentGl().BindFramebuffer)
#define glBindRenderbuffer (::yardstick::CurrentGl().BindRenderbuffer)
#define glBindTexture (::yardstick::CurrentGl().BindTexture)
#define glBindVertexArray (::yardstick::CurrentGl().BindVertexArray)
#define glBufferData (::yardstick::CurrentGl().BufferData)
#define glCheckFramebufferStatus (::yardstick::CurrentGl().CheckFramebufferStatus)
#define glClear (::yardstick::CurrentGl().Clear)
#define glClearBufferfv (::yardstick::CurrentGl().ClearBufferfv)
#define glClearBufferuiv (::yardstick::CurrentGl().ClearBufferuiv)
#define glClearDepth (::yardstick::CurrentGl().ClearDepth)
#define glClipControl (::yardstick::CurrentGl().ClipControl)
#define glCompileShader (::yardstick::CurrentGl().CompileShader)
#define glCreateProgram (::yardstick::CurrentGl().CreateProgram)
#define glCreateShader (::yardstick::CurrentGl().CreateShader)
#define glCullFace (::yardstick::CurrentGl().CullFace)
#define glDeleteBuffers (::yardstick::CurrentGl().DeleteBuffers)
#define glDeleteFramebuffers (::yardstick::CurrentGl().DeleteFramebuffers)
#define glDeleteProgram (::yardstick::CurrentGl().DeleteProgram)
#define glDeleteRenderbuffers (::yardstick::CurrentGl().DeleteRenderbuffers)
#define glDeleteShader (::yardstick::CurrentGl().DeleteShader)
#define glDeleteTextures (::yardstick::CurrentGl().DeleteTextures)
#define glDeleteVertexArrays (::yardstick::CurrentGl().DeleteVertexArrays)
#define glDepthFunc (::yardstick::CurrentGl().DepthFunc)
#define glDepthMask (::yardstick::CurrentGl().DepthMask)
#define glDisable (::yardstick::CurrentGl().Disable)
#define glDrawBuffer (::yardstick::CurrentGl().DrawBuffer)
#define glDrawBuffers (::yardstick::CurrentGl().DrawBuffers)
#define glDrawElements (::yardstick::CurrentGl().DrawElements)
#define glEnable (::yardstick::CurrentGl().Enable)
#define glEnableVertexAttribArray (::yardstick::CurrentGl().EnableVertexAttribArray)
#define glFinish (::yardstick::CurrentGl().Finish)
#define glFramebufferRenderbuffer (::yardstick::CurrentGl().FramebufferRenderbuffer)
#define glFramebufferTexture2D (::yardstick::CurrentGl().FramebufferTexture2D)
#define glFrontFace (::yardstick::CurrentGl().FrontFace)
#define glGenBuffers (::yardstick::CurrentGl().GenBuffers)
#define glGenFramebuffers (::yardstick::CurrentGl().GenFramebuffers)
#define glGenRenderbuffers (::yardstick::CurrentGl().GenRenderbuffers)
#define glGenTextures (::yardstick::CurrentGl().GenTextures)
#define glGenVertexArrays (::yardstick::CurrentGl().GenVertexArrays)
#define glGetError (::yardstick::CurrentGl().GetError)
#define glGetFloatv (::yardstick::CurrentGl().GetFloatv)
#define glGetIntegerv (::yardstick::CurrentGl().GetIntegerv)
#define glGetProgramInfoLog (::yardstick::CurrentGl().GetProgramInfoLog)
#define glGetProgramiv (::yardstick::CurrentGl().GetProgramiv)
#define glGetShaderInfoLog (::yardstick::CurrentGl().GetShaderInfoLog)
#define glGetShaderiv (::yardstick::CurrentGl().GetShaderiv)
#define glGetString (::yardstick::CurrentGl().GetString)
#define glGetStringi (::yardstick::CurrentGl().GetStringi)
#define glGetUniformLocation (::yardstick::CurrentGl().GetUniformLocation)
#define glLinkProgram (::yardstick::CurrentGl().LinkProgram)
#define glPixelStorei (::yardstick::CurrentGl().PixelStorei)
#define glPolygonOffset (::yardstick::CurrentGl().PolygonOffset)
#define glReadBuffer (::yardstick::CurrentGl().ReadBuffer)
#define glReadPixels (::yardstick::CurrentGl().ReadPixels)
#define glRenderbufferStorage (::yardstick::CurrentGl().RenderbufferStorage)
#define glScissor (::yardstick::CurrentGl().Scissor)
#define glShaderSource (::yardstick::CurrentGl().ShaderSource)
#define glTexParameterf (::yardstick::CurrentGl().TexParameterf)
#define glTexParameteri (::yardstick::CurrentGl().TexParameteri)
#define glTexStorage2D (::yardstick::CurrentGl().TexStorage2D)
#define glTexSubImage2D (::yardstick::CurrentGl().TexSubImage2D)
#define glUniform1f (::yardstick::CurrentGl().Uniform1f)
#define glUniform1i (::yardstick::CurrentGl().Uniform1i)
#define glUniform1ui (::yardstick::CurrentGl().Uniform1ui)
#define glUniform2f (::yardstick::CurrentGl().Uniform2f)
#define glUniform3f (::yardstick::CurrentGl().Uniform3f)
#define glUniform4f (::yardstick::CurrentGl().Uniform4f)
#define glUniformMatrix3fv (::yardstick::CurrentGl().UniformMatrix3fv)
#define glUniformMatrix4fv (::yardstick::CurrentGl().UniformMatrix4fv)
#define glUseProgram (::yardstick::CurrentGl().UseProgram)
#define glVertexAttribPointer (::yardstick::CurrentGl().VertexAttribPointer)
#define glViewport (::yardstick::CurrentGl().Viewport)
