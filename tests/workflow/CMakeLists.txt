dockbench_test(workflow_tests
  SOURCES calib_request_test.cpp layout_fit_test.cpp outcome_test.cpp pose_filter_test.cpp
          pose_frames_test.cpp pose_pixels_test.cpp
          pose_request_test.cpp study_request_test.cpp
  LIBS dockbench::workflow dockbench::render)
target_include_directories(workflow_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/pose
  ${PROJECT_SOURCE_DIR}/tests/track)
