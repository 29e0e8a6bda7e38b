# SPDX-License-Identifier: Apache-2.0
nbv_add_library(aria
  SOURCES calibration.cc scene.cc scene_info.cc semidense.cc snippets.cc trajectory.cc
  DEPS nbv_geometry nlohmann_json::nlohmann_json)

nbv_add_executable(nbv_scene SOURCES nbv_scene_main.cc DEPS nbv_aria nbv_point_cloud_io nbv_viz CLI11::CLI11)

nbv_add_test(nbv_aria_test
  SOURCES calibration_test.cc readers_test.cc snippets_test.cc
  DEPS nbv_aria nbv_aria_fixtures)
