add_library(dockbench_layout
  src/check.cpp
  src/design_report.cpp
  src/design.cpp
  src/design_cells.cpp
  src/design_json.cpp
  src/design_placement.cpp
  src/design_score.cpp
  src/design_search.cpp
  src/design_spec.cpp
  src/detectability.cpp
  src/distance_summary.cpp
  src/envelope.cpp
  src/report.cpp
)
add_library(dockbench::layout ALIAS dockbench_layout)
target_include_directories(dockbench_layout PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_layout PROPERTIES EXPORT_NAME layout)
target_link_libraries(dockbench_layout
  PUBLIC dockbench::pose dockbench::io
  PRIVATE Ceres::ceres TBB::tbb nlohmann_json::nlohmann_json $<BUILD_INTERFACE:dockbench_warnings>)
dockbench_precompile(dockbench_layout)
