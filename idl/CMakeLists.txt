# SPDX-License-Identifier: Apache-2.0
# The generated C is compiled once into nbv_idl (idlc_generate's INTERFACE sources would be
# recompiled by every target that links them).
idlc_generate(TARGET nbv_idl_generated FILES nbv.idl WARNINGS no-implicit-extensibility)
add_library(nbv_idl STATIC)
target_link_libraries(nbv_idl PRIVATE nbv_idl_generated PUBLIC CycloneDDS::ddsc)
target_include_directories(nbv_idl PUBLIC ${CMAKE_CURRENT_BINARY_DIR})
