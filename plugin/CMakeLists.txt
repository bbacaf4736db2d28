# MuJoCo-facing physics: the only code that sets mjcb_* callbacks.
file(GLOB QUADSIM_PLUGIN_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/*.cc)
add_library(quadsim_plugin STATIC ${QUADSIM_PLUGIN_SOURCES})
target_include_directories(quadsim_plugin PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(quadsim_plugin PUBLIC quadsim_controller mujoco::mujoco Threads::Threads)
target_compile_options(quadsim_plugin PRIVATE -Wall -Wextra)
