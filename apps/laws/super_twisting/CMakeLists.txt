# The super-twisting example law (README.md here): a shared library through the C ABI of
# controller/abi/quadsim_law.h, as a law built outside quadsim would be, and the same source as
# a static library that the tests link directly (bit-identical flights either way).
add_library(quadsim_sta SHARED sta_law.cc)
target_link_libraries(quadsim_sta PRIVATE quadsim_law_abi)
set_target_properties(quadsim_sta PROPERTIES CXX_VISIBILITY_PRESET hidden
                      VISIBILITY_INLINES_HIDDEN ON)
# -Bsymbolic: the library calls its own functions even when the program exports the same names.
target_link_options(quadsim_sta PRIVATE -Wl,-Bsymbolic)
target_compile_options(quadsim_sta PRIVATE -Wall -Wextra)

add_library(quadsim_sta_static STATIC sta_law.cc)
target_link_libraries(quadsim_sta_static PUBLIC quadsim_law_abi)
target_compile_options(quadsim_sta_static PRIVATE -Wall -Wextra)

install(TARGETS quadsim_sta LIBRARY DESTINATION ${CMAKE_INSTALL_LIBDIR}/quadsim)
