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
# The Python module (python/, docs/python.md): pybind11 from Debian. Not in
# the sanitized build (an interpreter would need the sanitizer runtime
# preloaded).
if(DOCKBENCH_SANITIZE OR DOCKBENCH_FUZZ)
  set(dockbench_python_default OFF)
else()
  set(dockbench_python_default ON)
endif()
option(DOCKBENCH_PYTHON "Build the dockbench Python module" ${dockbench_python_default})
if(DOCKBENCH_PYTHON)
  # The static libraries are linked into the module, a shared object, so
  # they are position independent. Hidden visibility (nothing of theirs is
  # exported from any binary: the executables export nothing, the module
  # only its init function) and -fno-semantic-interposition let calls and
  # data within them stay direct, as in the (PIE) executables.
  set(CMAKE_POSITION_INDEPENDENT_CODE ON)
  set(CMAKE_CXX_VISIBILITY_PRESET hidden)
  set(CMAKE_VISIBILITY_INLINES_HIDDEN ON)
  add_compile_options($<$<CXX_COMPILER_ID:GNU>:-fno-semantic-interposition>)
  # Debian's interpreter, whose numpy and pytest scripts/install-deps.sh
  # installs, unless told otherwise (-DPython3_EXECUTABLE=...): a python3
  # found first on PATH (pyenv, a venv) has neither.
  if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
    set(Python3_EXECUTABLE /usr/bin/python3 CACHE FILEPATH "The interpreter of the Python module")
  endif()
  find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
  find_package(pybind11 CONFIG REQUIRED)
  set(DOCKBENCH_PYTHON_INSTALL_DIR
    "lib/python${Python3_VERSION_MAJOR}.${Python3_VERSION_MINOR}/dist-packages"
    CACHE STRING "Where cmake --install puts the Python module, under the prefix")
endif()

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

# LLVM's linker where installed: it links the test and fuzz executables in a
# fraction of the default linker's time (the sanitized build's links ~90 s ->
# under 10 s here). Results do not depend on the linker.
find_program(DOCKBENCH_LLD ld.lld)
option(DOCKBENCH_USE_LLD "Link with ld.lld when it is installed" ON)
if(DOCKBENCH_USE_LLD AND DOCKBENCH_LLD)
  add_link_options(-fuse-ld=lld)
endif()

include(GNUInstallDirs)
find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(Ceres 2.1 REQUIRED)
# Each library links the OpenCV modules its sources use, and only those
# (videoio: the tests that write a video to read back). --video's plugin
# (apps/video_plugin.h) reads with FFmpeg's libraries, which a run without
# --video does not load.
set(DOCKBENCH_OPENCV_COMPONENTS core imgproc calib3d features2d imgcodecs aruco)
find_package(OpenCV 4 REQUIRED COMPONENTS ${DOCKBENCH_OPENCV_COMPONENTS} videoio)
find_package(yaml-cpp REQUIRED)
find_package(PkgConfig REQUIRED)
pkg_check_modules(FFMPEG REQUIRED IMPORTED_TARGET libavformat libavcodec libswscale libavutil)
# The footage's JPEGs and dockbench's PNGs are read and written with these
# directly (io/src/image_codecs.h); imgcodecs, in a plugin, has the rest.
find_package(Threads REQUIRED)
find_package(JPEG REQUIRED)
find_package(PNG REQUIRED)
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

# Precompiled headers: the third-party headers every target parses (Eigen,
# OpenCV, yaml-cpp, nlohmann_json, and Ceres, GoogleTest or CLI11 where used)
# are parsed once per target instead of once per source file. Measured on a
# clean build here (2 cores): clang's sanitized build 7m05 -> 6m09; gcc's
# Release build gets slower (its 180 MB precompiled headers cost more to load
# than the parsing they save), so the default is on for clang only. Each
# target builds its own, so definitions and flags stay the target's.
if(CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
  set(dockbench_pch_default ON)
else()
  set(dockbench_pch_default OFF)
endif()
option(DOCKBENCH_PCH "Precompile third-party headers per target" ${dockbench_pch_default})
# Unity builds: each target's sources compiled four to a translation unit, so
# that the headers they share (Eigen, Ceres, OpenCV, gtest, pybind11) are
# parsed a quarter as often. A clean Release build here (2 cores): 10 min in
# CI's last run without them (beside other work), 4m15 with them (idle);
# outputs byte-identical (scripts/fixture-reports.sh, the pool footage) and
# benchmarks unchanged. The price: a file's names at namespace
# scope, anonymous ones too, must not clash with its batch's (renamed where
# they did), and an edit recompiles its batch of four.
option(DOCKBENCH_UNITY "Compile each target's sources in batches of four" ON)
set(CMAKE_UNITY_BUILD ${DOCKBENCH_UNITY})
set(CMAKE_UNITY_BUILD_BATCH_SIZE 4)
set(DOCKBENCH_PCH_HEADERS <algorithm> <cmath> <filesystem> <fstream> <map> <optional> <sstream>
  <string> <vector> <Eigen/Core> <Eigen/Geometry> <opencv2/core.hpp> <opencv2/imgproc.hpp>
  <yaml-cpp/yaml.h> <nlohmann/json.hpp>)
function(dockbench_precompile target)
  if(DOCKBENCH_PCH)
    target_precompile_headers(${target} PRIVATE ${DOCKBENCH_PCH_HEADERS} ${ARGN})
  endif()
endfunction()

# The plugins (io/plugin.h) of the build tree, where its programs, tests and
# Python module find them.
set(DOCKBENCH_PLUGIN_DIR ${PROJECT_BINARY_DIR}/lib/dockbench)
# The plugins' interface, named by the files that define it: a plugin left
# from another build (an older install, a build tree's stale copy) is
# refused by name instead of called through a vtable it does not have.
set(dockbench_plugin_interface ${PROJECT_SOURCE_DIR}/apps/video_plugin.h
    ${PROJECT_SOURCE_DIR}/io/src/codecs_plugin.cpp ${PROJECT_SOURCE_DIR}/io/include/dockbench/io/plugin.h)
set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${dockbench_plugin_interface})
set(dockbench_plugin_text "${PROJECT_VERSION}")
foreach(file ${dockbench_plugin_interface})
  file(READ ${file} text)
  string(APPEND dockbench_plugin_text "${text}")
endforeach()
string(SHA256 dockbench_plugin_hash "${dockbench_plugin_text}")
string(SUBSTRING ${dockbench_plugin_hash} 0 16 DOCKBENCH_PLUGIN_ABI)
add_subdirectory(pose)
add_subdirectory(io)
add_subdirectory(peer)
add_subdirectory(calib)
add_subdirectory(navigation)
add_subdirectory(groundtest)
add_subdirectory(layout)
add_subdirectory(render)
add_subdirectory(lights)
add_subdirectory(track)
add_subdirectory(workflow)
add_subdirectory(apps)
if(DOCKBENCH_PYTHON)
  add_subdirectory(python)
endif()

# Install: the libraries with their public headers, the command line, a CMake
# package (find_package(dockbench CONFIG)) and a pkg-config file; the test
# suite builds a small consumer against an installed tree (tests/install/).
set(dockbench_libraries dockbench_pose dockbench_io dockbench_peer dockbench_calib dockbench_navigation dockbench_groundtest dockbench_layout
  dockbench_render dockbench_lights dockbench_track dockbench_workflow)
install(TARGETS ${dockbench_libraries} EXPORT dockbenchTargets
  ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
  LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}
  INCLUDES DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
install(TARGETS dockbench RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR})
install(TARGETS dockbench_video dockbench_codecs LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/dockbench)
foreach(dir pose io peer calib navigation groundtest layout render lights track workflow)
  install(DIRECTORY ${dir}/include/ DESTINATION ${CMAKE_INSTALL_INCLUDEDIR})
endforeach()
set(dockbench_cmake_dir ${CMAKE_INSTALL_LIBDIR}/cmake/dockbench)
install(EXPORT dockbenchTargets NAMESPACE dockbench:: DESTINATION ${dockbench_cmake_dir})
include(CMakePackageConfigHelpers)
string(REPLACE ";" " " DOCKBENCH_OPENCV_COMPONENTS "${DOCKBENCH_OPENCV_COMPONENTS}")
configure_package_config_file(cmake/dockbenchConfig.cmake.in
  ${CMAKE_CURRENT_BINARY_DIR}/dockbenchConfig.cmake INSTALL_DESTINATION ${dockbench_cmake_dir})
write_basic_package_version_file(${CMAKE_CURRENT_BINARY_DIR}/dockbenchConfigVersion.cmake
  COMPATIBILITY SameMinorVersion)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dockbenchConfig.cmake
  ${CMAKE_CURRENT_BINARY_DIR}/dockbenchConfigVersion.cmake DESTINATION ${dockbench_cmake_dir})
configure_file(cmake/dockbench.pc.in ${CMAKE_CURRENT_BINARY_DIR}/dockbench.pc @ONLY)
install(FILES ${CMAKE_CURRENT_BINARY_DIR}/dockbench.pc DESTINATION ${CMAKE_INSTALL_LIBDIR}/pkgconfig)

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
