dockbench_test(cli_tests
  SOURCES cli_test.cpp cli_pose_test.cpp cli_calib_test.cpp cli_study_test.cpp
          output_safety_test.cpp bad_input_test.cpp
  LIBS dockbench_cli nlohmann_json::nlohmann_json opencv_imgproc)
