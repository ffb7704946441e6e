include(GoogleTest)

# Tests find fixtures/ through this definition, never through ../shared.
set(DOCKBENCH_FIXTURES_DIR "${PROJECT_SOURCE_DIR}/fixtures")
# Numbers measured on data outside the repository (tests/data/README.md).
set(DOCKBENCH_TESTS_DATA_DIR "${CMAKE_CURRENT_SOURCE_DIR}/data")

# The slow suites run in the Release build only (scripts/test.sh); the
# sanitized build (scripts/configure-san.sh) turns this off and so does not
# compile them.
option(DOCKBENCH_SLOW_TESTS "Build the test executables labelled slow" ON)

function(dockbench_test name)
  cmake_parse_arguments(T "" "LABEL" "SOURCES;LIBS" ${ARGN})
  if(T_LABEL STREQUAL "slow" AND NOT DOCKBENCH_SLOW_TESTS)
    return()
  endif()
  add_executable(${name} ${T_SOURCES})
  target_link_libraries(${name} PRIVATE ${T_LIBS} GTest::gtest GTest::gtest_main dockbench_warnings)
  target_include_directories(${name} PRIVATE ${PROJECT_SOURCE_DIR}/tests/common)
  # The code under test is the libraries', built as configured; in the
  # Release build the tests' own code (fixtures, assertions, gtest) is not
  # optimised: -O0 compiles lights_test.cpp in 4.7 s against 6.7 s at -O1
  # and 7.1 s at -O3 (gcc, here), and the suite's run time stays the
  # libraries'. Not in the sanitized build: instrumented -O0 test code made
  # its suite 252 -> 381 s of CPU.
  if(CMAKE_BUILD_TYPE STREQUAL "Release")
    target_compile_options(${name} PRIVATE -O0)
  endif()
  target_compile_definitions(${name} PRIVATE
    DOCKBENCH_FIXTURES_DIR="${DOCKBENCH_FIXTURES_DIR}"
    DOCKBENCH_TESTS_DATA_DIR="${DOCKBENCH_TESTS_DATA_DIR}")
  # A precompiled header pays for itself from about three sources on.
  list(LENGTH T_SOURCES n_sources)
  if(n_sources GREATER_EQUAL 3)
    dockbench_precompile(${name} <gtest/gtest.h>)
  endif()
  if(T_LABEL)
    gtest_discover_tests(${name} PROPERTIES LABELS ${T_LABEL} DISCOVERY_TIMEOUT 60)
  else()
    gtest_discover_tests(${name} PROPERTIES LABELS quick DISCOVERY_TIMEOUT 60)
  endif()
endfunction()

add_subdirectory(pose)
add_subdirectory(io)
add_subdirectory(peer)
add_subdirectory(calib)
add_subdirectory(apps)
add_subdirectory(navigation)
add_subdirectory(groundtest)
add_subdirectory(layout)
add_subdirectory(lights)
add_subdirectory(track)
add_subdirectory(render)
add_subdirectory(workflow)

# The Python module's tests (pytest, tests/python/): against the build tree's
# module and command line, writing nothing into the source tree.
if(DOCKBENCH_PYTHON)
  add_test(NAME Python.Module
    COMMAND ${Python3_EXECUTABLE} -m pytest -q -p no:cacheprovider ${CMAKE_CURRENT_SOURCE_DIR}/python)
  set_tests_properties(Python.Module PROPERTIES LABELS quick ENVIRONMENT
    "PYTHONPATH=${PROJECT_BINARY_DIR}/python;PYTHONDONTWRITEBYTECODE=1;DOCKBENCH_FIXTURES_DIR=${DOCKBENCH_FIXTURES_DIR};DOCKBENCH_CLI=$<TARGET_FILE:dockbench>")
endif()

# An installed tree is consumable: find_package(dockbench CONFIG) and
# pkg-config each build a small program against it (tests/install/run.sh).
# Not in the sanitized build, whose libraries need the sanitizer runtime.
if(NOT DOCKBENCH_SANITIZE AND NOT DOCKBENCH_FUZZ)
  add_test(NAME Install.AConsumerBuildsAgainstTheInstalledTree
    COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/run.sh ${PROJECT_BINARY_DIR}
      ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install-test)
  set_tests_properties(Install.AConsumerBuildsAgainstTheInstalledTree PROPERTIES
    LABELS install TIMEOUT 300)
endif()

# The labelling aid for the real-footage labels (tests/data/README.md); built
# with the slow suites, which use the labels.
if(DOCKBENCH_SLOW_TESTS)
  add_executable(label_sheet tools/label_sheet.cpp)
  target_link_libraries(label_sheet PRIVATE ${OpenCV_LIBS} nlohmann_json::nlohmann_json dockbench_warnings)
endif()
