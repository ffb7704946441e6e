add_library(dockbench_cli
  cli.cpp
  outputs.cpp
  pose_command.cpp
  simulate_command.cpp
  groundtest_command.cpp
  layout_command.cpp
  calib_command.cpp
  calib_water_command.cpp
  frame_source.cpp
  calib_detect.cpp
  render_command.cpp
)
target_include_directories(dockbench_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dockbench_cli
  PUBLIC dockbench::pose dockbench::io dockbench::peer dockbench::calib dockbench::navigation dockbench::groundtest dockbench::layout dockbench::lights
    dockbench::render
  PRIVATE opencv_videoio opencv_imgcodecs opencv_imgproc CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt dockbench_warnings)
dockbench_precompile(dockbench_cli <CLI/CLI.hpp>)

add_executable(dockbench main.cpp)
target_link_libraries(dockbench PRIVATE dockbench_cli dockbench_warnings)
