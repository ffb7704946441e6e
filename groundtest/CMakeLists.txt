add_library(dockbench_groundtest
  src/metrics.cpp
  src/report.cpp
  src/robustness.cpp
  src/runner.cpp
  src/study.cpp
)
add_library(dockbench::groundtest ALIAS dockbench_groundtest)
target_include_directories(dockbench_groundtest PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_groundtest PROPERTIES EXPORT_NAME groundtest)
target_link_libraries(dockbench_groundtest
  PUBLIC dockbench::pose dockbench::io dockbench::navigation dockbench::lights dockbench::render
  PRIVATE dockbench::peer TBB::tbb nlohmann_json::nlohmann_json $<BUILD_INTERFACE:dockbench_warnings>)
dockbench_precompile(dockbench_groundtest)
