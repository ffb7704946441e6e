dockbench_test(layout_tests
  SOURCES check_test.cpp design_test.cpp detectability_test.cpp distance_summary_test.cpp envelope_test.cpp
  LIBS dockbench::layout)
# Layout design searches with a known answer: the Release build only (a
# minute under the sanitizers).
dockbench_test(layout_design_search_tests
  SOURCES design_search_test.cpp
  LIBS dockbench::layout
  LABEL slow)
