# cmake -DLIBRARY=lib.a -DNM=nm -P check_no_gl_symbols.cmake: fails when LIBRARY has an
# undefined reference to an OpenGL function (gl + capital letter).
execute_process(COMMAND ${NM} -u ${LIBRARY} OUTPUT_VARIABLE undefined RESULT_VARIABLE status)
if(NOT status EQUAL 0)
  message(FATAL_ERROR "${NM} -u ${LIBRARY} failed (${status})")
endif()
string(REGEX MATCHALL "[ \t]U (gl[A-Z][A-Za-z0-9_]*)" hits "${undefined}")
if(hits)
  list(REMOVE_DUPLICATES hits)
  string(REPLACE " U " "" hits "${hits}")
  message(FATAL_ERROR "${LIBRARY} calls GL directly (add them to YARDSTICK_GL_FUNCTIONS in renderer/gl/gl_api.h): ${hits}")
endif()
message(STATUS "no direct GL symbol in ${LIBRARY}")
