# Printed figures, not pass/fail: frames/s of the OSMesa renderer at 1440x1440.
add_executable(render_bench render_bench.cc)
target_link_libraries(render_bench PRIVATE yardstick::renderer_gl yardstick::sensor yardstick::core
  opencv_core opencv_imgproc opencv_imgcodecs opencv_videoio)
target_compile_definitions(render_bench PRIVATE YARDSTICK_ASSETS_DIR="${PROJECT_SOURCE_DIR}/scenes/assets")
if(TARGET yardstick::renderer)
  # --scene FILE: benchmark a scene file through the scene model (parser, trajectories).
  target_link_libraries(render_bench PRIVATE yardstick::renderer)
  target_compile_definitions(render_bench PRIVATE YARDSTICK_HAVE_SCENE_MODEL)
endif()
