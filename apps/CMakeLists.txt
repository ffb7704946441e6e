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
  video_loader.cpp
  calib_detect.cpp
  render_command.cpp
)
target_include_directories(dockbench_cli PUBLIC ${CMAKE_CURRENT_SOURCE_DIR})
target_link_libraries(dockbench_cli
  PUBLIC dockbench::pose dockbench::io dockbench::peer dockbench::calib dockbench::navigation dockbench::groundtest dockbench::layout dockbench::lights dockbench::workflow
    dockbench::render
  PRIVATE opencv_imgproc CLI11::CLI11 nlohmann_json::nlohmann_json fmt::fmt dockbench_warnings)
dockbench_precompile(dockbench_cli <CLI/CLI.hpp>)

# --video's reader, loaded only by a run with --video (apps/video_plugin.h):
# FFmpeg's libraries stay out of every other run's start-up.
add_library(dockbench_video MODULE video_plugin.cpp)
target_link_libraries(dockbench_video PRIVATE PkgConfig::FFMPEG opencv_core dockbench_warnings)
set_target_properties(dockbench_video PROPERTIES PREFIX "lib" OUTPUT_NAME dockbench_video
  LIBRARY_OUTPUT_DIRECTORY ${DOCKBENCH_PLUGIN_DIR})
target_compile_definitions(dockbench_video PRIVATE DOCKBENCH_PLUGIN_ABI="${DOCKBENCH_PLUGIN_ABI}")
add_dependencies(dockbench_cli dockbench_video)
# The commands parse flags and print; the work is in the libraries, built as
# configured. -O1 compiles calib_water_command.cpp in 8.2 s against 11.9 s
# at -O3 (gcc, here).
if(CMAKE_BUILD_TYPE STREQUAL "Release")
  target_compile_options(dockbench_cli PRIVATE -O1)
elseif(DOCKBENCH_SANITIZE)
  target_compile_options(dockbench_cli PRIVATE -O0)
endif()

add_executable(dockbench main.cpp)
target_link_libraries(dockbench PRIVATE dockbench_cli dockbench_warnings)
