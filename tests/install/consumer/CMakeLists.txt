# A project that uses an installed quadsim through find_package (tests/install/test_install.sh).
cmake_minimum_required(VERSION 3.16)
project(quadsim_consumer LANGUAGES CXX)
set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
find_package(quadsim 0.1 REQUIRED)
add_executable(consumer main.cc)
target_link_libraries(consumer PRIVATE quadsim::controller)
