# The tracker: a filter over the lights' observations through an approach
# (tracker.h) and the offline smoother of a recorded one (smoother.h). Above
# lights/ and pose/: it takes identified or unidentified light centres, not
# images.
add_library(dockbench_track
  src/association.cpp
  src/deciding.cpp
  src/history.cpp
  src/light_update.cpp
  src/motion.cpp
  src/smoother.cpp
  src/tracker.cpp
)
add_library(dockbench::track ALIAS dockbench_track)
target_include_directories(dockbench_track PUBLIC
  $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  $<INSTALL_INTERFACE:${CMAKE_INSTALL_INCLUDEDIR}>)
set_target_properties(dockbench_track PROPERTIES EXPORT_NAME track)
target_link_libraries(dockbench_track
  PUBLIC dockbench::pose
  PRIVATE $<BUILD_INTERFACE:dockbench_warnings>)
