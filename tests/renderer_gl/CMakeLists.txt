yardstick_add_test(renderer_gl_test
  SOURCES mesh_loader_test.cc render_ground_truth_test.cc gl_projection_test.cc test_scene.cc
  LIBS yardstick::renderer_gl yardstick::sensor yardstick::core opencv_core opencv_imgproc)
target_compile_definitions(renderer_gl_test PRIVATE YARDSTICK_ASSETS_DIR="${PROJECT_SOURCE_DIR}/scenes/assets")

# Laminated (specular) and bent code sheets against the mirror geometry and the analytic cylinder.
yardstick_add_test(laminate_curl_test
  SOURCES laminate_curl_test.cc test_scene.cc
  LIBS yardstick::renderer_gl yardstick::renderer yardstick::core opencv_core opencv_imgproc)

yardstick_add_test(sensor_test
  SOURCES sensor_model_test.cc
  LIBS yardstick::sensor yardstick::core opencv_core opencv_imgproc)

yardstick_add_test(rolling_shutter_test
  SOURCES rolling_shutter_test.cc test_scene.cc
  LIBS yardstick::render_pipeline yardstick::renderer_gl yardstick::sensor yardstick::renderer yardstick::core opencv_core)

# The EGL backend against OSMesa (the same bytes on llvmpipe), on threads and beside OSMesa.
yardstick_add_test(egl_backend_test
  SOURCES egl_backend_test.cc
  LIBS yardstick::renderer_gl yardstick::renderer yardstick::core opencv_core)

# Every gl* call goes through gl_api.h's table: the library must not reference a GL symbol
# itself (a call missing from YARDSTICK_GL_FUNCTIONS would reach OSMesa's export, which on a
# GPU's EGL context draws nothing).
add_test(NAME renderer_gl_links_no_gl_symbol
  COMMAND ${CMAKE_COMMAND} -DLIBRARY=$<TARGET_FILE:yardstick_renderer_gl> -DNM=${CMAKE_NM}
          -P ${CMAKE_CURRENT_SOURCE_DIR}/check_no_gl_symbols.cmake)
