# Scene model, trajectories and ground-truth geometry (no GL): eval may link this target.
# Owned by the renderer's scene-model work; the GL backend and the sensor model live in
# gl/ and sensor/ with their own targets.
add_library(yardstick_renderer
  field_sources.cc
  ground_truth.cc
  memory_frame_source.cc
  run_folder_writer.cc
  scene_layout.cc
  scene_yaml.cc
  scene_yaml_code_sheets.cc
  scene_yaml_field_sources.cc
  scene_yaml_markers.cc
  scene_yaml_objects.cc
  scene_yaml_settings.cc
  scene_yaml_setup.cc
  scene_yaml_trajectory.cc
  scene_yaml_writer.cc
  setup_bias.cc
  trajectory.cc
)
add_library(yardstick::renderer ALIAS yardstick_renderer)
target_link_libraries(yardstick_renderer
  PUBLIC yardstick::core opencv_core
  PRIVATE yaml-cpp opencv_imgproc opencv_imgcodecs opencv_videoio OpenImageIO::OpenImageIO)

if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sensor/CMakeLists.txt)
  add_subdirectory(sensor)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gl/CMakeLists.txt)
  add_subdirectory(gl)
endif()
add_subdirectory(video)

# The render pipeline needs the sensor model (renderer/sensor) and the video codec
# (renderer/video) but not GL: the app hands it a factory for FrameRenderer instances (the OSMesa
# backend, or a test double).
if(TARGET yardstick::sensor)
  add_library(yardstick_render_pipeline
    render_pipeline.cc
  )
  add_library(yardstick::render_pipeline ALIAS yardstick_render_pipeline)
  target_link_libraries(yardstick_render_pipeline
    PUBLIC yardstick::renderer yardstick::sensor yardstick::core opencv_core
    PRIVATE yardstick::video opencv_imgproc)
endif()
