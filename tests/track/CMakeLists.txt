dockbench_test(track_tests
  SOURCES tracker_test.cpp motion_test.cpp
  LIBS dockbench::track dockbench::io dockbench::render)
target_include_directories(track_tests PRIVATE ${PROJECT_SOURCE_DIR}/track/src)
# Statistics over thousands of frames: the Release build only (minutes
# under the sanitizers).
dockbench_test(track_accuracy_tests
  SOURCES tracker_accuracy_test.cpp
  LIBS dockbench::track dockbench::io dockbench::render
  LABEL slow)
