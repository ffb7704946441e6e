dockbench_test(track_tests
  SOURCES tracker_test.cpp
  LIBS dockbench::track dockbench::io dockbench::render)
# Statistics over thousands of frames: the Release build only (minutes
# under the sanitizers).
dockbench_test(track_accuracy_tests
  SOURCES tracker_accuracy_test.cpp
  LIBS dockbench::track dockbench::io dockbench::render
  LABEL slow)
