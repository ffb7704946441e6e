dockbench_test(peer_tests
  SOURCES opencv_pnp_test.cpp
  LIBS dockbench::peer)
target_include_directories(peer_tests PRIVATE ${PROJECT_SOURCE_DIR}/tests/pose)
