dockbench_test(pose_unit_tests
  SOURCES camera_test.cpp euler_test.cpp layout_test.cpp
          rpnp_test.cpp refine_test.cpp estimate_test.cpp
          flat_port_test.cpp dome_port_test.cpp
          synthetic_test.cpp
  LIBS dockbench::pose dockbench::io dockbench::peer)
dockbench_test(pose_accuracy_tests
  SOURCES accuracy_test.cpp
  LIBS dockbench::pose dockbench::io dockbench::peer
  LABEL slow)
