dockbench_test(io_tests
  SOURCES camera_io_test.cpp frame_reader_test.cpp image_codecs_test.cpp image_io_test.cpp
          layout_io_test.cpp
          observations_io_test.cpp
          output_set_test.cpp pose_writer_test.cpp
  LIBS dockbench::io dockbench::peer opencv_imgcodecs)
# The codecs' header is internal to the library: it is in its src/.
target_include_directories(io_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/pose
  ${PROJECT_SOURCE_DIR}/io/src)
