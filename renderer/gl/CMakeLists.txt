# OSMesa (llvmpipe) backend of FrameRenderer. Debian's OSMesa exports every GL 4.5 entry
# point, so no loader is used (GL_GLEXT_PROTOTYPES); libGL must never be linked next to it
# (glGetString then returns NULL), hence only the OpenCV components named here.
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
find_package(assimp REQUIRED)

add_library(yardstick_renderer_gl
  gl_program.cc
  gl_projection.cc
  gpu_mesh.cc
  ground_texture.cc
  marker_texture.cc
  mesh_loader.cc
  osmesa_context.cc
  osmesa_renderer.cc
  shaders.cc
  shadow_map.cc
)
add_library(yardstick::renderer_gl ALIAS yardstick_renderer_gl)
target_compile_definitions(yardstick_renderer_gl PRIVATE GL_GLEXT_PROTOTYPES)
target_link_libraries(yardstick_renderer_gl
  PUBLIC yardstick::core opencv_core
  PRIVATE yardstick::sensor opencv_imgproc opencv_imgcodecs PkgConfig::OSMESA assimp::assimp)
