add_executable(pose_bench pose_bench.cpp)
target_link_libraries(pose_bench PRIVATE dockbench::pose benchmark::benchmark dockbench_warnings)
