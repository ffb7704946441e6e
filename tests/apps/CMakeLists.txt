dockbench_test(cli_tests
  SOURCES cli_test.cpp cli_pose_test.cpp cli_calib_test.cpp cli_study_test.cpp
          output_safety_test.cpp bad_input_test.cpp video_reader_test.cpp
  # videoio for the tests that write a video to read back (the commands load it
  # through the video plugin).
  LIBS dockbench_cli nlohmann_json::nlohmann_json opencv_imgproc opencv_imgcodecs opencv_videoio)

# What start-up loads: no video back-end and no image codecs (plugins that
# a run loads when it reads video or images), a bounded count of libraries
# (45 at this writing; 263 when videoio and imgcodecs were linked).
add_test(NAME Startup.NoVideoBackEndAndABoundedLibraryCount
  COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/startup_libraries.sh $<TARGET_FILE:dockbench> 60
          $<TARGET_FILE:dockbench_video>)
set_tests_properties(Startup.NoVideoBackEndAndABoundedLibraryCount PROPERTIES LABELS quick)
