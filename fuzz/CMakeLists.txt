# libFuzzer targets of the input readers and of model loading (scripts/fuzz.sh builds and runs
# them). Configured only with -DQUADSIM_BUILD_FUZZ=ON and clang (CC=clang CXX=clang++): the
# whole build is then instrumented for coverage and built with AddressSanitizer and
# UndefinedBehaviorSanitizer (top-level CMakeLists.txt).
foreach(target fuzz_scenario fuzz_study fuzz_gains fuzz_wind_csv fuzz_model)
  add_executable(${target} ${CMAKE_CURRENT_SOURCE_DIR}/${target}.cc)
  target_link_libraries(${target} PRIVATE quadsim_app)
  target_compile_definitions(${target} PRIVATE QUADSIM_SOURCE_DIR="${QUADSIM_SOURCE_DIR}")
  target_link_options(${target} PRIVATE -fsanitize=fuzzer)
endforeach()
