add_library(dockbench_groundtest
  src/instruments.cpp
  src/metrics.cpp
  src/report.cpp
  src/runner.cpp
  src/study.cpp
  src/survey.cpp
)
add_library(dockbench::groundtest ALIAS dockbench_groundtest)
target_include_directories(dockbench_groundtest PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(dockbench_groundtest
  PUBLIC dockbench::pose
  PRIVATE ${GeographicLib_LIBRARIES} TBB::tbb nlohmann_json::nlohmann_json dockbench_warnings)
dockbench_precompile(dockbench_groundtest)
target_include_directories(dockbench_groundtest PRIVATE ${GeographicLib_INCLUDE_DIRS})
