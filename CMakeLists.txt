# SPDX-License-Identifier: Apache-2.0
cmake_minimum_required(VERSION 3.22)
# C is needed because Cyclone's idlc generates C sources for the DDS types.
project(nbv VERSION 0.1.0 LANGUAGES C CXX)

set(CMAKE_CXX_STANDARD 17)
set(CMAKE_CXX_STANDARD_REQUIRED ON)
set(CMAKE_CXX_EXTENSIONS OFF)
set(CMAKE_EXPORT_COMPILE_COMMANDS ON)

if(NOT CMAKE_BUILD_TYPE AND NOT CMAKE_CONFIGURATION_TYPES)
  set(CMAKE_BUILD_TYPE Release CACHE STRING "Build type" FORCE)
endif()
# -O2 rather than CMake's -O3: the same speed for this code at a lower compile cost on 2 cores.
set(CMAKE_CXX_FLAGS_RELEASE "-O2 -DNDEBUG")
set(CMAKE_C_FLAGS_RELEASE "-O2 -DNDEBUG")

find_program(CCACHE_PROGRAM ccache)
if(CCACHE_PROGRAM)
  set(CMAKE_C_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
  set(CMAKE_CXX_COMPILER_LAUNCHER ${CCACHE_PROGRAM})
endif()

set(CMAKE_RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/bin)
set(CMAKE_LIBRARY_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)
set(CMAKE_ARCHIVE_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/lib)

# Before any find_package: CGAL's config declares BUILD_TESTING with a default of OFF, and the
# first declaration wins.
include(CTest)

find_package(Eigen3 3.4 REQUIRED NO_MODULE)
find_package(ZLIB REQUIRED)
find_package(zstd REQUIRED)
find_package(nlohmann_json 3.10 REQUIRED)
find_package(CLI11 REQUIRED)
find_package(yaml-cpp REQUIRED)
find_package(OpenSSL REQUIRED)
find_package(CGAL REQUIRED)
find_package(CycloneDDS 0.10 REQUIRED)
find_package(Torch REQUIRED)
find_package(embree 3 REQUIRED)
find_package(Threads REQUIRED)
find_package(OpenCV REQUIRED COMPONENTS core imgproc imgcodecs)
find_package(Catch2 2 REQUIRED)
# PCL: only the component libraries are linked (PCL_LIBRARIES would add all of VTK, Qt and OpenNI).
find_package(PCL 1.13 REQUIRED COMPONENTS common io kdtree search filters)
include(Catch)

include(cmake/nbv_helpers.cmake)

# The fuzzing build (fuzz/run_fuzzers.sh, docs/fuzzing.md): clang, every target instrumented.
option(NBV_FUZZ "Build the libFuzzer harnesses of fuzz/ (clang only)" OFF)
if(NBV_FUZZ)
  if(NOT CMAKE_CXX_COMPILER_ID STREQUAL "Clang")
    message(FATAL_ERROR "NBV_FUZZ needs clang (CC=clang CXX=clang++), not ${CMAKE_CXX_COMPILER_ID}")
  endif()
  add_compile_options(-fsanitize=fuzzer-no-link,address,undefined -fno-sanitize-recover=undefined -g)
  add_link_options(-fsanitize=address,undefined)
endif()

add_subdirectory(util)
add_subdirectory(geometry)
add_subdirectory(viz)
add_subdirectory(aria)
add_subdirectory(scene_gen)
add_subdirectory(oracle)
add_subdirectory(mapping)
add_subdirectory(store)
add_subdirectory(dataset)
add_subdirectory(vin)
add_subdirectory(guidance)
add_subdirectory(idl)
add_subdirectory(components)
add_subdirectory(planner)
add_subdirectory(bench)
add_subdirectory(tests)
if(NBV_FUZZ)
  add_subdirectory(fuzz)
endif()

include(cmake/nbv_layering.cmake)
nbv_write_library_links(${CMAKE_BINARY_DIR}/library_links.txt
  util geometry viz aria scene_gen oracle mapping store dataset vin guidance idl components planner)
add_test(NAME "library layering: links equal the graph in docs/architecture.md, none upward"
         COMMAND ${CMAKE_COMMAND} -DLINKS=${CMAKE_BINARY_DIR}/library_links.txt
                 -DDOC=${PROJECT_SOURCE_DIR}/docs/architecture.md -P ${PROJECT_SOURCE_DIR}/cmake/check_layering.cmake)
