find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Off-screen rendering (OSMesa) and H.264 encoding (libavcodec/libavformat).
file(GLOB QUADSIM_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cc)
add_library(quadsim_render STATIC ${QUADSIM_RENDER_SOURCES})
target_include_directories(quadsim_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(quadsim_render PUBLIC mujoco::mujoco PkgConfig::OSMESA PkgConfig::LIBAV
                      Eigen3::Eigen)
target_compile_options(quadsim_render PRIVATE -Wall -Wextra)

# Input files and outputs (io/), the flight runner (run/), studies (study/), the command
# wrappers (cli/): everything but main().
file(GLOB QUADSIM_APP_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/run/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/study/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
list(FILTER QUADSIM_APP_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
add_library(quadsim_app STATIC ${QUADSIM_APP_SOURCES})
target_include_directories(quadsim_app PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(quadsim_app PUBLIC quadsim_plugin quadsim_controller quadsim_render
                      yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11 Threads::Threads)
# No path of this machine is compiled in: the installed data folder relative to the installed
# binary, for apps/io/data_dir.cc.
if(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_DATADIR}")
  set(QUADSIM_RELATIVE_DATA_DIR "../share/quadsim")
else()
  file(RELATIVE_PATH QUADSIM_RELATIVE_DATA_DIR "/${CMAKE_INSTALL_BINDIR}"
       "/${CMAKE_INSTALL_DATADIR}/quadsim")
endif()
target_compile_definitions(quadsim_app PRIVATE
                           QUADSIM_RELATIVE_DATA_DIR="${QUADSIM_RELATIVE_DATA_DIR}")
target_compile_options(quadsim_app PRIVATE -Wall -Wextra)

add_executable(quadsim ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cc)
target_link_libraries(quadsim PRIVATE quadsim_app)
target_compile_options(quadsim PRIVATE -Wall -Wextra)
