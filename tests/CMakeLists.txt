find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per tests/test_*.cc, linked against every quadsim library.
file(GLOB QUADSIM_TEST_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/test_*.cc)
foreach(src ${QUADSIM_TEST_SOURCES})
  get_filename_component(name ${src} NAME_WE)
  add_executable(${name} ${src})
  target_link_libraries(${name} PRIVATE quadsim_app GTest::gtest GTest::gtest_main)
  target_compile_definitions(${name} PRIVATE QUADSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
  gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
endforeach()

# Benchmarks (Google Benchmark): tests/bench_*.cc, built but not run by ctest.
if(QUADSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
  file(GLOB QUADSIM_BENCH_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/bench_*.cc)
  foreach(src ${QUADSIM_BENCH_SOURCES})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE quadsim_app benchmark::benchmark)
  endforeach()
endif()
