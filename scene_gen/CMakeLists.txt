# SPDX-License-Identifier: Apache-2.0
nbv_add_library(scene_gen
  SOURCES depth_images.cc floor_plan.cc furniture.cc mesh_builder.cc scene_files.cc scene_generator.cc
          scene_layout.cc setting_ranges.cc slam_simulator.cc walk_planner.cc
  DEPS nbv_aria nbv_geometry nlohmann_json::nlohmann_json)
target_link_libraries(nbv_scene_gen PRIVATE opencv_core opencv_imgcodecs yaml-cpp Threads::Threads)

nbv_add_executable(nbv_sim SOURCES nbv_sim_main.cc DEPS nbv_scene_gen CLI11::CLI11)

nbv_add_test(nbv_scene_gen_test SOURCES floor_plan_test.cc scene_generator_test.cc setting_ranges_test.cc slam_simulator_test.cc DEPS nbv_scene_gen nbv_test_support)
