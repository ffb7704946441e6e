dockbench_test(track_tests
  SOURCES tracker_test.cpp
  LIBS dockbench::track dockbench::io dockbench::render)
