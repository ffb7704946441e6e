dockbench_test(groundtest_tests
  SOURCES metrics_test.cpp study_test.cpp runner_test.cpp robustness_test.cpp
  LIBS dockbench::groundtest)
