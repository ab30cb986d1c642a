# Scene model, trajectories and ground-truth geometry (no GL): eval may link this target.
# Owned by the renderer's scene-model work; the GL backend and the sensor model live in
# gl/ and sensor/ with their own targets.
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/sensor/CMakeLists.txt)
  add_subdirectory(sensor)
endif()
if(EXISTS ${CMAKE_CURRENT_SOURCE_DIR}/gl/CMakeLists.txt)
  add_subdirectory(gl)
endif()
