dockbench_test(calib_tests
  SOURCES calib_test.cpp detection_cache_test.cpp refractive_test.cpp view_set_test.cpp
          water_calibration_test.cpp
  LIBS dockbench::calib ${OpenCV_LIBS})
# Ray-traced renders of every view: seconds in Release, minutes under the
# sanitizers, so these run with the slow label (the Release suite only).
dockbench_test(calib_render_tests
  SOURCES targets_test.cpp water_test.cpp
  LIBS dockbench::calib dockbench::render ${OpenCV_LIBS}
  LABEL slow)
# Monte Carlo over calibrations: the slow label too.
dockbench_test(calib_sampling_tests
  SOURCES uncertainty_test.cpp
  LIBS dockbench::calib ${OpenCV_LIBS}
  LABEL slow)
