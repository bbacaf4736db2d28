# Pure C++/Eigen: no MuJoCo include may appear in this library.
file(GLOB QUADSIM_CONTROLLER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadsim_controller STATIC ${QUADSIM_CONTROLLER_SOURCES})
target_include_directories(quadsim_controller PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(quadsim_controller PUBLIC Eigen3::Eigen)
target_compile_options(quadsim_controller PRIVATE -Wall -Wextra)
