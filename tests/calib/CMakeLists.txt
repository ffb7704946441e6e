dockbench_test(calib_tests
  SOURCES calib_test.cpp targets_test.cpp water_test.cpp
  LIBS dockbench::calib ${OpenCV_LIBS})
