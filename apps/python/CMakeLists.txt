# Python bindings (pybind11, Debian's python3 with numpy): the package `quadsim` in
# <build>/python (PYTHONPATH), its pytest suite run by ctest. Off under the sanitizers
# (scripts/sanitize.sh): a module built with ASan cannot load into an uninstrumented python3.
option(QUADSIM_BUILD_PYTHON "Build the Python module quadsim (pybind11)" ON)
if(NOT QUADSIM_BUILD_PYTHON)
  return()
endif()
# Debian's interpreter: the first python3 on PATH may be another one, without numpy.
if(NOT DEFINED Python3_EXECUTABLE AND EXISTS /usr/bin/python3)
  set(Python3_EXECUTABLE /usr/bin/python3)
endif()
find_package(Python3 REQUIRED COMPONENTS Interpreter Development.Module)
find_package(pybind11 CONFIG REQUIRED)
set(QUADSIM_PYTHON_EXECUTABLE ${Python3_EXECUTABLE} CACHE INTERNAL "the python3 of the bindings")

set(QUADSIM_PYTHON_DIR ${PROJECT_BINARY_DIR}/python)
# NO_EXTRAS: no link-time optimisation (minutes on 2 cores for nothing measurable here).
pybind11_add_module(quadsim_python NO_EXTRAS ${CMAKE_CURRENT_SOURCE_DIR}/quadsim_py.cc)
set_target_properties(quadsim_python PROPERTIES OUTPUT_NAME _quadsim
                      LIBRARY_OUTPUT_DIRECTORY ${QUADSIM_PYTHON_DIR}/quadsim)
target_link_libraries(quadsim_python PRIVATE quadsim_app)
# The pure-Python part of the package, next to the module.
configure_file(${CMAKE_CURRENT_SOURCE_DIR}/quadsim/__init__.py
               ${QUADSIM_PYTHON_DIR}/quadsim/__init__.py COPYONLY)

# Its pytest suite (apps/python/tests) is a ctest test: tests/CMakeLists.txt.

# cmake --install: the package in P/lib/python3/dist-packages/quadsim (PYTHONPATH=that folder's
# parent, or a prefix already on Debian's sys.path such as /usr/local). Installed, it finds the
# shipped data in P/share/quadsim, four folders up from itself (quadsim/__init__.py).
set(QUADSIM_INSTALL_PYTHONDIR "lib/python3/dist-packages/quadsim")
install(TARGETS quadsim_python LIBRARY DESTINATION ${QUADSIM_INSTALL_PYTHONDIR})
install(FILES ${CMAKE_CURRENT_SOURCE_DIR}/quadsim/__init__.py
        DESTINATION ${QUADSIM_INSTALL_PYTHONDIR})
