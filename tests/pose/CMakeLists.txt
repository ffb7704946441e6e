dockbench_test(pose_unit_tests
  SOURCES camera_test.cpp euler_test.cpp layout_test.cpp
          rpnp_test.cpp refine_test.cpp estimate_test.cpp
          flat_port_test.cpp dome_port_test.cpp
          synthetic_test.cpp projection_jacobian_test.cpp symmetry_test.cpp
  LIBS dockbench::pose dockbench::io dockbench::peer)
# The refinement's projection derivative is internal: its header is in pose/src/.
target_include_directories(pose_unit_tests PRIVATE ${PROJECT_SOURCE_DIR}/pose/src)
dockbench_test(pose_accuracy_tests
  SOURCES accuracy_test.cpp
  LIBS dockbench::pose dockbench::io dockbench::peer
  LABEL slow)
