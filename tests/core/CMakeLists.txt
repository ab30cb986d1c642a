# Ceres only for its Jet type: the distortion polynomial's derivative path (distortion_test).
find_package(Ceres REQUIRED)
yardstick_add_test(core_test
  SOURCES atomic_write_test.cc camera_test.cc coco_test.cc image_io_test.cc marker_geometry_test.cc payload_test.cc pose_test.cc qr_decode_test.cc qr_rectify_test.cc qr_symbol_test.cc rng_test.cc run_folder_test.cc statistics_test.cc
    distortion_test.cc geometry_test.cc image_list_test.cc yaml_reader_test.cc parallel_for_test.cc output_guard_test.cc world_test.cc
  LIBS yardstick::core opencv_core opencv_imgproc opencv_imgcodecs Ceres::ceres)

# Output folders written whole (WriteFolderAtomic, WriteFilesAtomic, FileNames).
yardstick_add_test(output_folder_test SOURCES output_folder_test.cc LIBS yardstick::core)
# DataDir: $YARDSTICK_DATA_DIR, and the places it names when there is no scenes/.
yardstick_add_test(data_dir_test SOURCES data_dir_test.cc LIBS yardstick::core)
# RunProcess: exit codes, 127 for a missing program, quiet output.
yardstick_add_test(subprocess_test SOURCES subprocess_test.cc LIBS yardstick::core)
# StringPrintf: snprintf's formats, no truncation.
yardstick_add_test(string_printf_test SOURCES string_printf_test.cc LIBS yardstick::core)
# Seeds and rates as typed on the command line (core/flag_text).
yardstick_add_test(flag_text_test SOURCES flag_text_test.cc LIBS yardstick::core)
# Inputs that cannot exhaust memory or block (core/input_file), and what the readers refuse:
# duplicate YAML keys, a camera without distortion, forged image headers, gaps in a run's frames.
yardstick_add_test(input_file_test
  SOURCES input_file_test.cc input_readers_test.cc image_header_test.cc run_folder_frames_test.cc
  LIBS yardstick::core opencv_core)
# Outputs that would replace or delete an input or each other (core/output_guard).
yardstick_add_test(output_guard_test SOURCES output_guard_test.cc LIBS yardstick::core)
