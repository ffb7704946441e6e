dockbench_test(layout_tests
  SOURCES check_test.cpp design_test.cpp detectability_test.cpp distance_summary_test.cpp envelope_test.cpp
  LIBS dockbench::layout)
