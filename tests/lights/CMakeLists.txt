dockbench_test(lights_tests
  SOURCES lights_test.cpp sequence_report_test.cpp
          match_stages_test.cpp second_look_test.cpp unseen_lights_test.cpp
          ambiguity_spread_test.cpp components_test.cpp background_map_test.cpp
          core_window_test.cpp cut_disc_test.cpp
  LIBS dockbench::lights dockbench::render dockbench::navigation dockbench::groundtest)
# The matcher's stages are internal to the library: their header is in its src/.
target_include_directories(lights_tests PRIVATE ${PROJECT_SOURCE_DIR}/lights/src)
dockbench_test(lights_sequence_tests
  SOURCES sequence_test.cpp pool_footage_test.cpp core_centre_test.cpp
          rendered_core_test.cpp
  LIBS dockbench::lights dockbench::workflow dockbench::render dockbench::groundtest
    opencv_imgcodecs
  LABEL slow)
