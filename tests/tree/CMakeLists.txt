# The caps the tree keeps (issue #14), one ctest each; a failure names the file and the cap.
# Run by hand: /usr/bin/python3 tests/tree/check_tree.py CHECK --source . --build build
if(EXISTS /usr/bin/python3)
  set(yardstick_tree_python /usr/bin/python3)
else()
  find_package(Python3 REQUIRED COMPONENTS Interpreter)
  set(yardstick_tree_python ${Python3_EXECUTABLE})
endif()
set(yardstick_tree_check ${yardstick_tree_python} ${CMAKE_CURRENT_SOURCE_DIR}/check_tree.py)

add_test(NAME TreeTest.AppTotalsAtMost900Lines
  COMMAND ${yardstick_tree_check} app-lines --source ${PROJECT_SOURCE_DIR})
add_test(NAME TreeTest.NoLibrarySourceFileOver600Lines
  COMMAND ${yardstick_tree_check} file-lines --source ${PROJECT_SOURCE_DIR})
add_test(NAME TreeTest.CtestNamesArePrintableWithoutAddresses
  COMMAND ${yardstick_tree_check} ctest-names --source ${PROJECT_SOURCE_DIR} --build ${CMAKE_BINARY_DIR})
add_test(NAME TreeTest.ClangFormatClean
  COMMAND ${yardstick_tree_check} clang-format --source ${PROJECT_SOURCE_DIR})
# Exit 77: clang-format is not installed (the message says so).
set_tests_properties(TreeTest.ClangFormatClean PROPERTIES SKIP_RETURN_CODE 77)
set_tests_properties(TreeTest.AppTotalsAtMost900Lines TreeTest.NoLibrarySourceFileOver600Lines
  TreeTest.CtestNamesArePrintableWithoutAddresses TreeTest.ClangFormatClean PROPERTIES LABELS tree)
