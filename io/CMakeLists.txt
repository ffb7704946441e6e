# Files in and out: camera, layout and observation files, images and frame
# readers, atomic output sets, YAML field readers, report number formats and
# the pose writers. Everything above the core that reads or writes links it.
add_library(dockbench_io
  src/camera_io.cpp
  src/file_util.cpp
  src/frame_reader.cpp
  src/image_codecs.cpp
  src/image_io.cpp
  src/json_text.cpp
  src/layout_io.cpp
  src/observations_io.cpp
  src/frame_times.cpp
  src/output_set.cpp
  src/plugin.cpp
  src/pose_writer.cpp
  src/yaml_expansion.cpp
)
add_library(dockbench::io ALIAS dockbench_io)
target_include_directories(dockbench_io PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_io PROPERTIES EXPORT_NAME io)
target_link_libraries(dockbench_io
  PUBLIC dockbench::pose opencv_core yaml-cpp nlohmann_json::nlohmann_json ${CMAKE_DL_LIBS}
    Threads::Threads
  PRIVATE JPEG::JPEG PNG::PNG $<BUILD_INTERFACE:dockbench_warnings>)
dockbench_precompile(dockbench_io)

# The plugins (io/plugin.h) are found relative to the program or module that
# loads them: the build tree's lib/dockbench, the installed tree's
# <libdir>/dockbench (from bin/, and from the Python module's folder), then
# the configured prefix's.
if(DOCKBENCH_PYTHON)
  set(dockbench_python_dir "${DOCKBENCH_PYTHON_INSTALL_DIR}")
else()
  set(dockbench_python_dir "${CMAKE_INSTALL_BINDIR}")
endif()
file(RELATIVE_PATH dockbench_python_to_plugins "/prefix/${dockbench_python_dir}"
  "/prefix/${CMAKE_INSTALL_LIBDIR}/dockbench")
set_source_files_properties(src/plugin.cpp PROPERTIES COMPILE_DEFINITIONS
  "DOCKBENCH_PLUGIN_ABI=\"${DOCKBENCH_PLUGIN_ABI}\";DOCKBENCH_INSTALL_LIBDIR=\"${CMAKE_INSTALL_LIBDIR}\";DOCKBENCH_PYTHON_TO_PLUGINS=\"${dockbench_python_to_plugins}\";DOCKBENCH_INSTALLED_PLUGINS=\"${CMAKE_INSTALL_FULL_LIBDIR}/dockbench\"")

# libdockbench_codecs.so: OpenCV's imgcodecs, loaded by the first image read
# or written (io/src/codecs_plugin.cpp).
add_library(dockbench_codecs MODULE src/codecs_plugin.cpp)
target_link_libraries(dockbench_codecs PRIVATE opencv_imgcodecs opencv_core dockbench_warnings)
set_target_properties(dockbench_codecs PROPERTIES PREFIX "lib"
  LIBRARY_OUTPUT_DIRECTORY ${DOCKBENCH_PLUGIN_DIR})
target_compile_definitions(dockbench_codecs PRIVATE DOCKBENCH_PLUGIN_ABI="${DOCKBENCH_PLUGIN_ABI}")
add_dependencies(dockbench_io dockbench_codecs)
