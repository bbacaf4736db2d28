# cmake --install BUILD --prefix P installs
#   P/bin/quadsim
#   P/share/quadsim/{models, apps/scenarios, apps/gains, apps/studies, docs}   the source tree's
#       layout, so the shipped scenarios' relative paths (model: ../../models/...) resolve
#       unchanged, and the binary finds it as ../share/quadsim (apps/io/data_dir.h)
#   P/lib/libquadsim_{controller,plugin,render,app}.a
#   P/lib/quadsim/libquadsim_video.so   the video module, loaded by bin/quadsim only for a video
#       (apps/run/video_module.h)
#   P/lib/quadsim/libquadsim_sta.so   the super-twisting example law (apps/laws/super_twisting)
#   P/include/quadsim/{controller,plugin,apps}/...   with -I P/include/quadsim the source tree's
#       includes work: #include "controller/control/flight_loop.h"
#   P/lib/python3/dist-packages/quadsim   the Python package (apps/python), when built
#   P/lib/cmake/quadsim/quadsim-config.cmake   find_package(quadsim) with the targets
#       quadsim::controller (no MuJoCo), quadsim::plugin, quadsim::render, quadsim::app, the
#       header-only quadsim::law_abi (the C ABI of a control law) and the executable
#       quadsim::quadsim
include(CMakePackageConfigHelpers)

set(QUADSIM_INSTALL_INCLUDEDIR "${CMAKE_INSTALL_INCLUDEDIR}/quadsim")
set(QUADSIM_INSTALL_DATADIR "${CMAKE_INSTALL_DATADIR}/quadsim")
set(QUADSIM_INSTALL_CMAKEDIR "${CMAKE_INSTALL_LIBDIR}/cmake/quadsim")

set(QUADSIM_LIBRARIES quadsim_controller quadsim_plugin quadsim_render quadsim_app)
foreach(lib ${QUADSIM_LIBRARIES})
  string(REGEX REPLACE "^quadsim_" "" name ${lib})
  set_target_properties(${lib} PROPERTIES EXPORT_NAME ${name})
  target_include_directories(${lib} PUBLIC $<INSTALL_INTERFACE:${QUADSIM_INSTALL_INCLUDEDIR}>)
endforeach()

# The header-only C ABI of control laws (controller/abi/quadsim_law.h): quadsim::law_abi.
set_target_properties(quadsim_law_abi PROPERTIES EXPORT_NAME law_abi)
target_include_directories(quadsim_law_abi INTERFACE
                           $<INSTALL_INTERFACE:${QUADSIM_INSTALL_INCLUDEDIR}>)

install(TARGETS quadsim ${QUADSIM_LIBRARIES} quadsim_law_abi EXPORT quadsim-targets
        RUNTIME DESTINATION ${CMAKE_INSTALL_BINDIR}
        ARCHIVE DESTINATION ${CMAKE_INSTALL_LIBDIR}
        LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR})

install(TARGETS quadsim_video LIBRARY DESTINATION ${QUADSIM_INSTALL_MODULEDIR})

# Headers, keeping their paths relative to the source tree.
foreach(folder controller plugin apps)
  file(GLOB_RECURSE headers RELATIVE ${PROJECT_SOURCE_DIR} CONFIGURE_DEPENDS
       ${PROJECT_SOURCE_DIR}/${folder}/*.h)
  foreach(h ${headers})
    get_filename_component(dir ${h} DIRECTORY)
    install(FILES ${PROJECT_SOURCE_DIR}/${h} DESTINATION ${QUADSIM_INSTALL_INCLUDEDIR}/${dir})
  endforeach()
endforeach()

# Data: models, scenarios, gains, studies (with their results), and the documentation.
install(DIRECTORY ${PROJECT_SOURCE_DIR}/models/ DESTINATION ${QUADSIM_INSTALL_DATADIR}/models)
foreach(folder scenarios gains studies)
  install(DIRECTORY ${PROJECT_SOURCE_DIR}/apps/${folder}/
          DESTINATION ${QUADSIM_INSTALL_DATADIR}/apps/${folder})
endforeach()
install(DIRECTORY ${PROJECT_SOURCE_DIR}/docs/ DESTINATION ${QUADSIM_INSTALL_DATADIR}/docs)

# The CMake package.
install(EXPORT quadsim-targets NAMESPACE quadsim:: DESTINATION ${QUADSIM_INSTALL_CMAKEDIR})
configure_package_config_file(${PROJECT_SOURCE_DIR}/cmake/quadsim-config.cmake.in
                              ${PROJECT_BINARY_DIR}/quadsim-config.cmake
                              INSTALL_DESTINATION ${QUADSIM_INSTALL_CMAKEDIR})
write_basic_package_version_file(${PROJECT_BINARY_DIR}/quadsim-config-version.cmake
                                 VERSION ${PROJECT_VERSION} COMPATIBILITY SameMinorVersion)
install(FILES ${PROJECT_BINARY_DIR}/quadsim-config.cmake
              ${PROJECT_BINARY_DIR}/quadsim-config-version.cmake
        DESTINATION ${QUADSIM_INSTALL_CMAKEDIR})
