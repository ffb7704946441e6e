dockbench_test(groundtest_tests
  SOURCES metrics_test.cpp instruments_test.cpp study_test.cpp runner_test.cpp
  LIBS dockbench::groundtest ${GeographicLib_LIBRARIES})
target_include_directories(groundtest_tests PRIVATE ${GeographicLib_INCLUDE_DIRS})
