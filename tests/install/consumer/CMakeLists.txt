# A program outside the dockbench tree that uses an installed dockbench
# through find_package(dockbench CONFIG) only (tests/install/run.sh).
cmake_minimum_required(VERSION 3.20)
project(dockbench_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(dockbench 0.1 CONFIG REQUIRED)
add_executable(consumer consumer.cpp)
target_link_libraries(consumer PRIVATE dockbench::lights dockbench::render dockbench::calib
  dockbench::navigation dockbench::groundtest dockbench::layout)
