#pragma once

#include <string>

namespace yardstick {

// GLSL 4.50 sources of the backend's programs. Every surface program writes three targets:
// 0 colour (RGBA8 holding b, g, r, 1 so the read-back bytes are BGRA), 1 instance mask
// (R16UI), 2 depth along the optical axis in metres (R32F; disabled by glDrawBuffers unless
// asked for).
std::string SurfaceVertexShader();
std::string GroundFragmentShader();
std::string ObjectFragmentShader();
std::string MarkerFragmentShader();
std::string ShadowVertexShader();
std::string ShadowFragmentShader();

}  // namespace yardstick
