# SPDX-License-Identifier: Apache-2.0
# Project-wide helpers: one library per folder, one Catch2 test executable per library.

set(NBV_WARNINGS -Wall -Wextra)

# nbv_add_library(NAME SOURCES ... [DEPS ...]): a static library nbv_<NAME> rooted at the repo top.
function(nbv_add_library name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_library(nbv_${name} STATIC ${ARG_SOURCES})
  target_include_directories(nbv_${name} PUBLIC ${PROJECT_SOURCE_DIR})
  target_compile_options(nbv_${name} PRIVATE ${NBV_WARNINGS})
  target_link_libraries(nbv_${name} PUBLIC ${ARG_DEPS})
endfunction()

# nbv_add_executable(NAME SOURCES ... [DEPS ...]): a command-line tool in build/bin/.
function(nbv_add_executable name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${NBV_WARNINGS})
  target_link_libraries(${name} PRIVATE ${ARG_DEPS})
endfunction()

# nbv_add_test(NAME SOURCES ... [DEPS ...]): a Catch2 executable whose cases CTest discovers.
function(nbv_add_test name)
  cmake_parse_arguments(ARG "" "" "SOURCES;DEPS" ${ARGN})
  add_executable(${name} ${ARG_SOURCES})
  target_compile_options(${name} PRIVATE ${NBV_WARNINGS})
  target_link_libraries(${name} PRIVATE nbv_catch_main ${ARG_DEPS})
  set_target_properties(${name} PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)
  catch_discover_tests(${name}
    WORKING_DIRECTORY ${CMAKE_BINARY_DIR}
    PROPERTIES ENVIRONMENT "NBV_BIN_DIR=${CMAKE_BINARY_DIR}/bin" SKIP_RETURN_CODE 77)
endfunction()
