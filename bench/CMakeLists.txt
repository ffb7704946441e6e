add_executable(pose_bench pose_bench.cpp)
target_link_libraries(pose_bench PRIVATE dockbench::pose dockbench::io dockbench::peer benchmark::benchmark dockbench_warnings)

add_executable(groundtest_bench groundtest_bench.cpp)
target_link_libraries(groundtest_bench PRIVATE dockbench::groundtest benchmark::benchmark dockbench_warnings)
target_compile_definitions(groundtest_bench PRIVATE DOCKBENCH_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")

add_executable(layout_bench layout_bench.cpp)
target_link_libraries(layout_bench PRIVATE dockbench::layout benchmark::benchmark dockbench_warnings)

add_executable(lights_bench lights_bench.cpp)
target_link_libraries(lights_bench PRIVATE dockbench::lights dockbench::render opencv_imgcodecs benchmark::benchmark dockbench_warnings)
target_compile_definitions(lights_bench PRIVATE DOCKBENCH_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")

add_executable(calib_bench calib_bench.cpp)
target_link_libraries(calib_bench PRIVATE dockbench::calib ${OpenCV_LIBS} benchmark::benchmark dockbench_warnings)
target_compile_definitions(calib_bench PRIVATE DOCKBENCH_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")

add_executable(pose_pixels_bench pose_pixels_bench.cpp)
target_link_libraries(pose_pixels_bench PRIVATE dockbench::workflow benchmark::benchmark dockbench_warnings)

add_executable(track_bench track_bench.cpp)
target_link_libraries(track_bench PRIVATE dockbench::track dockbench::io dockbench::peer dockbench::render benchmark::benchmark dockbench_warnings)
target_include_directories(track_bench PRIVATE ${PROJECT_SOURCE_DIR}/tests/track)
target_compile_definitions(track_bench PRIVATE DOCKBENCH_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")
