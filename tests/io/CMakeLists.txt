dockbench_test(io_tests
  SOURCES camera_io_test.cpp frame_reader_test.cpp image_codecs_test.cpp image_io_test.cpp
          layout_io_test.cpp
          observations_io_test.cpp
          output_set_test.cpp plugin_test.cpp pose_writer_test.cpp
  LIBS dockbench::io dockbench::peer opencv_imgcodecs)
# The codecs' header is internal to the library: it is in its src/.
target_include_directories(io_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/pose
  ${PROJECT_SOURCE_DIR}/io/src)
# PluginTest's plugins: this build's beside the test program, another
# build's (and one with no twin) in stale/, which the test searches first.
function(dockbench_test_plugin name abi value folder)
  add_library(${name} MODULE test_plugin.cpp)
  set_target_properties(${name} PROPERTIES PREFIX "lib" LIBRARY_OUTPUT_DIRECTORY ${folder}
    OUTPUT_NAME ${ARGN})
  target_compile_definitions(${name} PRIVATE TEST_PLUGIN_ABI="${abi}" TEST_PLUGIN_VALUE=${value})
  add_dependencies(io_tests ${name})
endfunction()
dockbench_test_plugin(test_plugin_current ${DOCKBENCH_PLUGIN_ABI} 42
  ${CMAKE_CURRENT_BINARY_DIR} dockbench_test_plugin)
dockbench_test_plugin(test_plugin_stale stale 7 ${CMAKE_CURRENT_BINARY_DIR}/stale
  dockbench_test_plugin)
dockbench_test_plugin(test_plugin_stale_only stale 7 ${CMAKE_CURRENT_BINARY_DIR}/stale
  dockbench_stale_only)
target_compile_definitions(io_tests PRIVATE
  TEST_STALE_PLUGIN_DIR="${CMAKE_CURRENT_BINARY_DIR}/stale")
