dockbench_test(render_tests
  SOURCES render_test.cpp trajectory_test.cpp blurred_disc_test.cpp
  LIBS dockbench::render opencv_imgproc)
# The disc's image through the PSF is internal to the library: its header is
# in its src/.
target_include_directories(render_tests PRIVATE ${PROJECT_SOURCE_DIR}/render/src)
