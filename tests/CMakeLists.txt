# SPDX-License-Identifier: Apache-2.0
add_library(nbv_catch_main STATIC support/catch_main.cc)
target_link_libraries(nbv_catch_main PUBLIC Catch2::Catch2)

add_library(nbv_test_support STATIC support/temp_dir.cc)
target_include_directories(nbv_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nbv_test_support PUBLIC nbv_util)
