cmake_minimum_required(VERSION 3.20)
project(dockbench VERSION 0.1.0 LANGUAGES CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

# A build type, not optimisation flags: users and CI pick the flags through it.
if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE RelWithDebInfo CACHE STRING "Build type" FORCE)
endif()

option(DOCKBENCH_WERROR "Treat compiler warnings as errors" OFF)
option(DOCKBENCH_BUILD_TESTS "Build the GoogleTest suite" ON)
option(DOCKBENCH_BUILD_BENCH "Build the Google Benchmark programs" ON)
option(DOCKBENCH_SANITIZE "Build everything with AddressSanitizer and UndefinedBehaviorSanitizer" OFF)
option(DOCKBENCH_FUZZ "Also build the libFuzzer targets (clang; implies the sanitizers)" OFF)

if(DOCKBENCH_SANITIZE OR DOCKBENCH_FUZZ)
  add_compile_options(-fsanitize=address,undefined -fno-sanitize-recover=undefined -fno-omit-frame-pointer)
  add_link_options(-fsanitize=address,undefined)
endif()
if(DOCKBENCH_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "DOCKBENCH_FUZZ needs clang (CXX=clang++)")
  endif()
  # Coverage instrumentation for the libraries; the targets add the fuzzer
  # main. The tests built alongside run as usual (the counters are inert).
  add_compile_options(-fsanitize=fuzzer-no-link)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
find_package(OpenCV 4 REQUIRED COMPONENTS core imgproc calib3d imgcodecs videoio aruco)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(fmt REQUIRED)
find_package(TBB REQUIRED)
list(APPEND CMAKE_MODULE_PATH /usr/share/cmake/geographiclib)
find_package(GeographicLib REQUIRED)

add_library(dockbench_warnings INTERFACE)
target_compile_options(dockbench_warnings INTERFACE -Wall -Wextra -Wpedantic
  $<$<CXX_COMPILER_ID:GNU>:-Wshadow=local>)
if(DOCKBENCH_WERROR)
  target_compile_options(dockbench_warnings INTERFACE -Werror)
endif()

add_subdirectory(pose)
add_subdirectory(calib)
add_subdirectory(groundtest)
add_subdirectory(layout)
add_subdirectory(render)
add_subdirectory(lights)
add_subdirectory(apps)

if(DOCKBENCH_BUILD_TESTS)
  enable_testing()
  find_package(GTest REQUIRED)
  add_subdirectory(tests)
endif()

if(DOCKBENCH_FUZZ)
  add_subdirectory(tests/fuzz)
endif()

if(DOCKBENCH_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  add_subdirectory(bench)
endif()
