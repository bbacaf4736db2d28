find_package(PkgConfig REQUIRED)
pkg_check_modules(OSMESA REQUIRED IMPORTED_TARGET osmesa)
pkg_check_modules(LIBAV REQUIRED IMPORTED_TARGET libavcodec libavformat libavutil libswscale)
find_package(yaml-cpp REQUIRED)
find_package(nlohmann_json 3 REQUIRED)
find_package(CLI11 REQUIRED)

# Off-screen rendering (OSMesa) and H.264 encoding (libavcodec/libavformat): the static library
# quadsim_render (quadsim::render: Renderer and VideoWriter, for programs that draw frames
# themselves), and the module libquadsim_video.so built from it (apps/render/video_session.h),
# which the quadsim binary loads with dlopen only for a run with video: neither the binary nor
# quadsim_app links OSMesa, LLVM or libav*.
file(GLOB QUADSIM_RENDER_SOURCES CONFIGURE_DEPENDS ${CMAKE_CURRENT_SOURCE_DIR}/render/*.cc)
list(FILTER QUADSIM_RENDER_SOURCES EXCLUDE REGEX ".*/video_module\\.cc$")
add_library(quadsim_render STATIC ${QUADSIM_RENDER_SOURCES})
set_target_properties(quadsim_render PROPERTIES POSITION_INDEPENDENT_CODE ON)
target_include_directories(quadsim_render PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(quadsim_render PUBLIC mujoco::mujoco PkgConfig::OSMESA PkgConfig::LIBAV
                      Eigen3::Eigen)
target_compile_options(quadsim_render PRIVATE -Wall -Wextra)

# The module's folder relative to the binary's: ../lib/quadsim when installed. In the build tree
# it goes to build/lib/quadsim, which is the same relative path from build/apps (quadsim) and
# build/tests (tests, benchmarks). apps/run/video_module.h.
if(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_LIBDIR}")
  set(QUADSIM_RELATIVE_MODULE_DIR "../lib/quadsim")
  set(QUADSIM_INSTALL_MODULEDIR "${CMAKE_INSTALL_PREFIX}/lib/quadsim")
else()
  file(RELATIVE_PATH QUADSIM_RELATIVE_MODULE_DIR "/${CMAKE_INSTALL_BINDIR}"
       "/${CMAKE_INSTALL_LIBDIR}/quadsim")
  set(QUADSIM_INSTALL_MODULEDIR "${CMAKE_INSTALL_LIBDIR}/quadsim")
endif()
set(QUADSIM_INSTALL_MODULEDIR "${QUADSIM_INSTALL_MODULEDIR}" PARENT_SCOPE)
get_filename_component(QUADSIM_BUILD_MODULEDIR
                       "${PROJECT_BINARY_DIR}/apps/${QUADSIM_RELATIVE_MODULE_DIR}" ABSOLUTE)
add_library(quadsim_video MODULE ${CMAKE_CURRENT_SOURCE_DIR}/render/video_module.cc)
target_link_libraries(quadsim_video PRIVATE quadsim_render)
set_target_properties(quadsim_video PROPERTIES LIBRARY_OUTPUT_DIRECTORY ${QUADSIM_BUILD_MODULEDIR}
                      CXX_VISIBILITY_PRESET hidden VISIBILITY_INLINES_HIDDEN ON)
target_compile_options(quadsim_video PRIVATE -Wall -Wextra)

# Input files and outputs (io/), the flight runner (run/), studies (study/), the command
# wrappers (cli/): everything but main().
file(GLOB QUADSIM_APP_SOURCES CONFIGURE_DEPENDS
     ${CMAKE_CURRENT_SOURCE_DIR}/io/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/run/*.cc
     ${CMAKE_CURRENT_SOURCE_DIR}/study/*.cc ${CMAKE_CURRENT_SOURCE_DIR}/cli/*.cc)
list(FILTER QUADSIM_APP_SOURCES EXCLUDE REGEX ".*/main\\.cc$")
add_library(quadsim_app STATIC ${QUADSIM_APP_SOURCES})
target_include_directories(quadsim_app PUBLIC $<BUILD_INTERFACE:${PROJECT_SOURCE_DIR}>)
target_link_libraries(quadsim_app PUBLIC quadsim_plugin quadsim_controller mujoco::mujoco
                      Eigen3::Eigen yaml-cpp nlohmann_json::nlohmann_json CLI11::CLI11
                      Threads::Threads ${CMAKE_DL_LIBS})
# A run with video needs the module built too.
add_dependencies(quadsim_app quadsim_video)
# No path of this machine is compiled in: the installed data folder relative to the installed
# binary, for apps/io/data_dir.cc.
if(IS_ABSOLUTE "${CMAKE_INSTALL_BINDIR}" OR IS_ABSOLUTE "${CMAKE_INSTALL_DATADIR}")
  set(QUADSIM_RELATIVE_DATA_DIR "../share/quadsim")
else()
  file(RELATIVE_PATH QUADSIM_RELATIVE_DATA_DIR "/${CMAKE_INSTALL_BINDIR}"
       "/${CMAKE_INSTALL_DATADIR}/quadsim")
endif()
target_compile_definitions(quadsim_app PRIVATE
                           QUADSIM_RELATIVE_DATA_DIR="${QUADSIM_RELATIVE_DATA_DIR}"
                           QUADSIM_RELATIVE_MODULE_DIR="${QUADSIM_RELATIVE_MODULE_DIR}")
target_compile_options(quadsim_app PRIVATE -Wall -Wextra)

add_executable(quadsim ${CMAKE_CURRENT_SOURCE_DIR}/cli/main.cc)
target_link_libraries(quadsim PRIVATE quadsim_app)
target_compile_definitions(quadsim PRIVATE QUADSIM_VERSION="${PROJECT_VERSION}")
target_compile_options(quadsim PRIVATE -Wall -Wextra)
add_subdirectory(laws/super_twisting)
add_subdirectory(python)
