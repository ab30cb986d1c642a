# Scene model, trajectories, layout and ground-truth geometry: no GL needed.
yardstick_add_test(renderer_scene_test
  SOURCES scene_yaml_test.cc trajectory_test.cc ground_truth_test.cc scene_layout_test.cc paper_yard_test.cc
          rolling_shutter_truth_test.cc paper_field_test.cc field_sources_test.cc
  LIBS yardstick::renderer yardstick::core opencv_core opencv_calib3d)

# The setup biases (calibration error, survey, print scale) through the scene parser: no GL.
yardstick_add_test(setup_bias_test
  SOURCES setup_bias_test.cc
  LIBS yardstick::renderer yardstick::core)

# Bent (curled) code sheets and laminate settings: geometry, ground truth, scene file. No GL.
yardstick_add_test(code_sheet_test
  SOURCES code_sheet_test.cc
  LIBS yardstick::renderer yardstick::core opencv_core)

# The render pipeline and run folder with a GL-free test double of the backend (needs the
# sensor model).
if(TARGET yardstick::render_pipeline)
  yardstick_add_test(renderer_run_folder_test
    SOURCES run_folder_test.cc
    LIBS yardstick::render_pipeline yardstick::renderer yardstick::core opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)
  # camera.yaml (calibrated) beside camera_true.yaml, and a biased run rendered again: no GL.
  yardstick_add_test(setup_bias_run_test
    SOURCES setup_bias_run_test.cc
    LIBS yardstick::render_pipeline yardstick::renderer yardstick::core opencv_core)
endif()

# The `yardstick render` command end to end, with the OSMesa backend.
if(TARGET yardstick::renderer_gl AND TARGET yardstick::render_pipeline)
  yardstick_add_test(renderer_cli_test
    SOURCES render_cli_test.cc render_video_cli_test.cc
    LIBS yardstick::renderer yardstick::core opencv_core opencv_imgproc opencv_imgcodecs opencv_calib3d)
  add_dependencies(renderer_cli_test yardstick)
endif()

# The video codec (H.264 / H.265 through FFmpeg) on synthetic frames: no GL.
yardstick_add_test(video_codec_test
  SOURCES video_codec_test.cc
  LIBS yardstick::video yardstick::core opencv_core opencv_imgproc)

# The field sensor and motion (docs/field-model.md sections 6 and 7): raw-space noise,
# depth-dependent defocus, auto exposure, vibration and hand-flown flights; no GL.
if(TARGET yardstick::sensor)
  yardstick_add_test(renderer_field_sensor_test
    SOURCES raw_noise_test.cc defocus_test.cc vibration_test.cc
    LIBS yardstick::sensor yardstick::renderer yardstick::core opencv_core opencv_imgproc)
endif()
if(TARGET yardstick::render_pipeline)
  yardstick_add_test(renderer_field_pipeline_test
    SOURCES field_pipeline_test.cc
    LIBS yardstick::render_pipeline yardstick::renderer yardstick::core opencv_core)
endif()
