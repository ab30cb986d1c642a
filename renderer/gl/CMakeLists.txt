# The OpenGL backends of FrameRenderer: OSMesa (llvmpipe) and EGL (a GPU, or llvmpipe through
# Mesa's EGL). GL entry points come from each context (gl_api.h), so nothing links libGL or
# libOpenGL: only libOSMesa and glvnd's libEGL, and only the OpenCV components named here.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(EGL REQUIRED IMPORTED_TARGET egl)
find_package(assimp REQUIRED)

add_library(yardstick_renderer_gl
  egl_context.cc
  gl_api.cc
  gl_program.cc
  gl_projection.cc
  gl_renderer.cc
  gpu_mesh.cc
  ground_texture.cc
  marker_texture.cc
  mesh_loader.cc
  osmesa_context.cc
  shaders.cc
  shadow_map.cc
)
add_library(yardstick::renderer_gl ALIAS yardstick_renderer_gl)
target_link_libraries(yardstick_renderer_gl
  PUBLIC yardstick::core opencv_core
  PRIVATE yardstick::sensor opencv_imgproc opencv_imgcodecs PkgConfig::OSMESA PkgConfig::EGL assimp::assimp)
