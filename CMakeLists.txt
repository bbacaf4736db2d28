cmake_minimum_required(VERSION 3.16)
project(quadsim VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_POSITION_INDEPENDENT_CODE ON)
if(NOT CMAKE_BUILD_TYPE)
  set(CMAKE_BUILD_TYPE Release)
endif()
set(CMAKE_CXX_FLAGS_RELEASE "-O2")

option(QUADSIM_BUILD_TESTS "Build the GoogleTest suite" ON)
option(QUADSIM_BUILD_BENCH "Build the Google Benchmark binaries" ON)

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(mujoco REQUIRED)
find_package(Threads REQUIRED)

# Source-tree locations the binaries use to find shipped models and scenarios.
set(QUADSIM_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")

add_subdirectory(controller)
add_subdirectory(plugin)
add_subdirectory(apps)

if(QUADSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
