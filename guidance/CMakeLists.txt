# SPDX-License-Identifier: Apache-2.0
# Next-view guidance for a person (docs/guidance.md): a recommendation a person can follow per
# update (recommendation), the mesh-free guidance loop in one process (guide) and nbv_guide.
nbv_add_library(guidance SOURCES guidance_eval.cc guide.cc recommendation.cc
  DEPS nbv_mapping nbv_vin_net nlohmann_json::nlohmann_json)
nbv_add_executable(nbv_guide SOURCES nbv_guide_main.cc DEPS nbv_guidance CLI11::CLI11)

nbv_add_test(nbv_guidance_test SOURCES recommendation_test.cc guide_test.cc
  DEPS nbv_guidance nbv_synthetic_scene)
add_dependencies(nbv_guidance_test nbv_guide nbv_scene)
