# Files in and out: camera, layout and observation files, images and frame
# readers, atomic output sets, YAML field readers, report number formats and
# the pose writers. Everything above the core that reads or writes links it.
add_library(dockbench_io
  src/camera_io.cpp
  src/file_util.cpp
  src/frame_reader.cpp
  src/image_io.cpp
  src/json_text.cpp
  src/layout_io.cpp
  src/observations_io.cpp
  src/output_set.cpp
  src/pose_writer.cpp
  src/yaml_expansion.cpp
)
add_library(dockbench::io ALIAS dockbench_io)
target_include_directories(dockbench_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_io PROPERTIES EXPORT_NAME io)
target_link_libraries(dockbench_io
  PUBLIC dockbench::pose opencv_core yaml-cpp nlohmann_json::nlohmann_json
  PRIVATE opencv_imgcodecs $<BUILD_INTERFACE:dockbench_warnings>)
dockbench_precompile(dockbench_io)
