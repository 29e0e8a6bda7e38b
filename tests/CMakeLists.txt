# SPDX-License-Identifier: Apache-2.0
add_library(nbv_catch_main STATIC support/catch_main.cc)
target_link_libraries(nbv_catch_main PUBLIC Catch2::Catch2)

add_library(nbv_test_support STATIC support/temp_dir.cc)
target_include_directories(nbv_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nbv_test_support PUBLIC nbv_util)

add_library(nbv_aria_fixtures STATIC support/aria_fixtures.cc)
target_link_libraries(nbv_aria_fixtures PUBLIC nbv_test_support nbv_geometry)

add_library(nbv_synthetic_scene STATIC support/synthetic_scene.cc)
target_link_libraries(nbv_synthetic_scene PUBLIC nbv_test_support nbv_scene_gen)

nbv_add_test(nbv_cli_test
  SOURCES nbv_label_cli_test.cc nbv_scene_cli_test.cc
  DEPS nbv_aria_fixtures nbv_synthetic_scene nlohmann_json::nlohmann_json)
add_dependencies(nbv_cli_test nbv_scene nbv_label)
