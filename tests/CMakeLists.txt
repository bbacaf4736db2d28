find_package(GTest REQUIRED)
include(GoogleTest)

# One test binary per tests/<library>/test_*.cc, linked against that library alone:
#   tests/controller -> quadsim_controller (so a MuJoCo dependency in controller/ fails to link)
#   tests/plugin     -> quadsim_plugin
#   tests/apps       -> quadsim_app (the command line, runner, studies, rendering)
function(quadsim_tests folder library)
  file(GLOB sources CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/test_*.cc)
  foreach(src ${sources})
    get_filename_component(name ${src} NAME_WE)
    add_executable(${name} ${src})
    target_link_libraries(${name} PRIVATE ${library} GTest::gtest GTest::gtest_main)
    target_compile_definitions(${name} PRIVATE QUADSIM_SOURCE_DIR="${QUADSIM_SOURCE_DIR}"
                               QUADSIM_BINARY_DIR="${PROJECT_BINARY_DIR}")
    gtest_discover_tests(${name} DISCOVERY_TIMEOUT 60 PROPERTIES TIMEOUT 300)
  endforeach()
  # Benchmarks (Google Benchmark): tests/<folder>/bench_*.cc, built but not run by ctest.
  if(QUADSIM_BUILD_BENCH)
    file(GLOB benches CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/${folder}/bench_*.cc)
    foreach(src ${benches})
      get_filename_component(name ${src} NAME_WE)
      add_executable(${name} ${src})
      target_link_libraries(${name} PRIVATE ${library} benchmark::benchmark)
      target_compile_definitions(${name} PRIVATE QUADSIM_SOURCE_DIR="${QUADSIM_SOURCE_DIR}")
    endforeach()
  endif()
endfunction()

if(QUADSIM_BUILD_BENCH)
  find_package(benchmark REQUIRED)
endif()
quadsim_tests(controller quadsim_controller)
quadsim_tests(plugin quadsim_plugin)
quadsim_tests(apps quadsim_app)
# The renderer's own tests use quadsim_render directly (quadsim_app only loads it as the video
# module, apps/run/video_module.h).
target_link_libraries(test_render PRIVATE quadsim_render)
if(TARGET bench_render)
  target_link_libraries(bench_render PRIVATE quadsim_render)
endif()

# Control laws through the C ABI (test_own_law): the super-twisting example linked directly
# beside its shared library, and one deliberately broken library per defect (laws/bad_law.cc).
set(QUADSIM_BAD_LAWS version symbol nan_start nan_later params create rotors old throw_create
    throw segv abort hang)
foreach(kind ${QUADSIM_BAD_LAWS})
  add_library(bad_law_${kind} SHARED ${CMAKE_CURRENT_SOURCE_DIR}/apps/laws/bad_law.cc)
  string(TOUPPER ${kind} upper)
  target_compile_definitions(bad_law_${kind} PRIVATE BAD_${upper})
  target_include_directories(bad_law_${kind} PRIVATE ${PROJECT_SOURCE_DIR})
  set_target_properties(bad_law_${kind} PROPERTIES LIBRARY_OUTPUT_DIRECTORY
                        ${CMAKE_CURRENT_BINARY_DIR}/laws)
  add_dependencies(test_own_law bad_law_${kind})
endforeach()
add_dependencies(test_own_law quadsim_sta)
target_link_libraries(test_own_law PRIVATE quadsim_sta_static)
target_compile_definitions(test_own_law PRIVATE
                           QUADSIM_STA_LIBRARY="$<TARGET_FILE:quadsim_sta>"
                           QUADSIM_BAD_LAW_DIR="${CMAKE_CURRENT_BINARY_DIR}/laws")

# The installed package (tests/install/test_install.sh): an install moved away from the build
# runs shipped scenarios from its own share folder, and a project finds it with find_package.
foreach(mode run consumer)
  if(mode STREQUAL run)
    set(name install_runs_without_source)
  else()
    set(name install_find_package)
  endif()
  add_test(NAME ${name}
           COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/install/test_install.sh ${mode}
                   ${CMAKE_COMMAND} ${PROJECT_BINARY_DIR} ${PROJECT_SOURCE_DIR})
  set_tests_properties(${name} PROPERTIES TIMEOUT 300 LABELS install)
endforeach()

# The Python bindings' pytest suite (apps/python/tests), with Debian's python3.
if(TARGET quadsim_python)
  add_test(NAME python_pytest
           COMMAND ${QUADSIM_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   ${PROJECT_SOURCE_DIR}/apps/python/tests)
  set_tests_properties(python_pytest PROPERTIES TIMEOUT 600 ENVIRONMENT
      "PYTHONPATH=${PROJECT_BINARY_DIR}/python;QUADSIM_BINARY_DIR=${PROJECT_BINARY_DIR};QUADSIM_SOURCE_DIR=${PROJECT_SOURCE_DIR}")
endif()

# The layering rules (one mj_step, callbacks only in plugin/, controller/ pure).
add_test(NAME architecture_layering
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/architecture/check_layering.sh ${PROJECT_SOURCE_DIR})
