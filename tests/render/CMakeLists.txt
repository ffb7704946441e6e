dockbench_test(render_tests
  SOURCES render_test.cpp trajectory_test.cpp
  LIBS dockbench::render)
