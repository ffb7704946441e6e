dockbench_test(layout_tests
  SOURCES layout_check_test.cpp
  LIBS dockbench::layout)
