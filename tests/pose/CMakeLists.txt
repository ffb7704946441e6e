dockbench_test(pose_unit_tests
  SOURCES camera_test.cpp camera_io_test.cpp euler_test.cpp layout_test.cpp
          observations_io_test.cpp rpnp_test.cpp refine_test.cpp estimate_test.cpp
          flat_port_test.cpp dome_port_test.cpp output_set_test.cpp
          synthetic_test.cpp pose_writer_test.cpp
  LIBS dockbench::pose dockbench::peer)
dockbench_test(pose_accuracy_tests
  SOURCES accuracy_test.cpp
  LIBS dockbench::pose dockbench::peer
  LABEL slow)
