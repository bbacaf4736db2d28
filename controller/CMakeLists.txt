# Pure C++/Eigen: vehicle, control, trajectory, wind, sim, tune. No MuJoCo.
#
# The build enforces it: configuring fails if any source here includes a MuJoCo header, and
# quadsim_controller links Eigen alone (plus libdl, for the laws controller/abi/ loads), so its
# tests (tests/controller, which link only this library) fail to link if MuJoCo code crept in
# another way.
file(GLOB_RECURSE QUADSIM_CONTROLLER_FILES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/*.h)
foreach(f ${QUADSIM_CONTROLLER_FILES})
  file(STRINGS ${f} bad REGEX "^[ \t]*#[ \t]*include[ \t]*[<\"](mujoco|plugin/|apps/)")
  if(bad)
    message(FATAL_ERROR "${f}: controller/ must not include MuJoCo, plugin/ or apps/: ${bad}")
  endif()
endforeach()
set(QUADSIM_CONTROLLER_SOURCES ${QUADSIM_CONTROLLER_FILES})
list(FILTER QUADSIM_CONTROLLER_SOURCES INCLUDE REGEX ".*\\.cc$")
add_library(quadsim_controller STATIC ${QUADSIM_CONTROLLER_SOURCES})
target_include_directories(quadsim_controller PUBLIC
                           $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(quadsim_controller PUBLIC Eigen3::Eigen Threads::Threads ${CMAKE_DL_LIBS})
target_compile_options(quadsim_controller PRIVATE -Wall -Wextra)

# The C ABI of a control law in a shared library (abi/quadsim_law.h), header only: what a law
# built outside quadsim links (installed as quadsim::law_abi; docs/own-law.md).
add_library(quadsim_law_abi INTERFACE)
target_include_directories(quadsim_law_abi INTERFACE $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
