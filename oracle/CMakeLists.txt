# SPDX-License-Identifier: Apache-2.0
nbv_add_library(oracle
  SOURCES candidate_generator.cc candidate_rules.cc depth_renderer.cc labels_json.cc mesh_crop.cc
          oracle_labeler.cc point_cloud_tree.cc rri_binning.cc rri_scorer.cc
  DEPS nbv_aria nbv_geometry nlohmann_json::nlohmann_json Threads::Threads)

nbv_add_test(nbv_oracle_test
  SOURCES candidate_generator_test.cc depth_renderer_test.cc oracle_labeler_test.cc rri_binning_test.cc
          rri_scorer_test.cc
  DEPS nbv_oracle nbv_scene_gen nbv_test_support)
