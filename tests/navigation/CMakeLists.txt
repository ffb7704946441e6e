dockbench_test(navigation_tests
  SOURCES instruments_test.cpp survey_test.cpp
  LIBS dockbench::navigation ${GeographicLib_LIBRARIES})
target_include_directories(navigation_tests PRIVATE ${GeographicLib_INCLUDE_DIRS})
