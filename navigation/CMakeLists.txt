# Where the station and the vehicle are in the world: compass and geodetic
# readings turned into station-frame poses, the station's survey, and the
# navigation fix of a camera posed against the station. Used by the ground
# study (truth from instruments) and by pose-from-frames (--survey).
add_library(dockbench_navigation
  src/instruments.cpp
  src/survey.cpp
)
add_library(dockbench::navigation ALIAS dockbench_navigation)
target_include_directories(dockbench_navigation PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_navigation PROPERTIES EXPORT_NAME navigation)
target_link_libraries(dockbench_navigation
  PUBLIC dockbench::pose dockbench::io
  PRIVATE ${GeographicLib_LIBRARIES} $<BUILD_INTERFACE:dockbench_warnings>)
target_include_directories(dockbench_navigation PRIVATE $<BUILD_INTERFACE:${GeographicLib_INCLUDE_DIRS}>)
