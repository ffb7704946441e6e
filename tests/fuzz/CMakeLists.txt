# libFuzzer targets (clang only): configure with -DDOCKBENCH_FUZZ=ON and
# CXX=clang++; scripts/fuzz.sh builds and runs each for a bounded time.
foreach(target fuzz_layout fuzz_camera fuzz_observations fuzz_envelope fuzz_study fuzz_target fuzz_solvers fuzz_design_spec
       fuzz_detection_cache fuzz_survey fuzz_matcher fuzz_image fuzz_detector fuzz_tracker)
  add_executable(${target} ${target}.cpp)
  target_link_libraries(${target} PRIVATE dockbench::pose dockbench::io dockbench::peer dockbench::calib dockbench::navigation dockbench::groundtest dockbench::layout
                        dockbench::lights dockbench::track)
  target_compile_options(${target} PRIVATE -fsanitize=fuzzer)
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
  target_compile_definitions(${target} PRIVATE DOCKBENCH_FIXTURES_DIR="${PROJECT_SOURCE_DIR}/fixtures")
endforeach()
