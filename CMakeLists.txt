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
# libFuzzer targets (fuzz/, scripts/fuzz.sh): needs clang (CC=clang CXX=clang++); instruments
# the whole build with coverage, AddressSanitizer and UndefinedBehaviorSanitizer.
option(QUADSIM_BUILD_FUZZ "Build the libFuzzer targets of fuzz/ (clang only)" OFF)
if(QUADSIM_BUILD_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "QUADSIM_BUILD_FUZZ needs clang: configure with CC=clang CXX=clang++")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined
                      -fno-omit-frame-pointer -g)
  add_link_options(-fsanitize=address,undefined)
endif()

find_package(Eigen3 3.3 REQUIRED NO_MODULE)
find_package(mujoco REQUIRED)
find_package(Threads REQUIRED)

include(GNUInstallDirs)

# The tests and benchmarks find the source tree through this compile definition. quadsim itself
# compiles in no path: it finds its data at run time (apps/io/data_dir.h), from a build folder
# through this file, which names the source tree.
set(QUADSIM_SOURCE_DIR "${CMAKE_CURRENT_SOURCE_DIR}")
file(WRITE "${PROJECT_BINARY_DIR}/quadsim-source-dir" "${QUADSIM_SOURCE_DIR}\n")

add_subdirectory(controller)
add_subdirectory(plugin)
add_subdirectory(apps)

# cmake --install: binary, data, libraries, headers and the CMake package (cmake/install.cmake).
include(cmake/install.cmake)

if(QUADSIM_BUILD_FUZZ)
  add_subdirectory(fuzz)
endif()

if(QUADSIM_BUILD_TESTS)
  enable_testing()
  add_subdirectory(tests)
endif()
