# SPDX-License-Identifier: Apache-2.0
# The closed loop (docs/closed_loop.md): episodes that pick a view, capture it, grow the
# reconstruction and pick again, with the policies that choose and the metrics that judge them.
# vin_policy.cc is the only file here that compiles against LibTorch.
nbv_add_library(planner
  SOURCES capture.cc episode.cc focus.cc episode_journal.cc policies.cc reconstruction_metrics.cc rollout_report.cc
          rollout_viewer.cc tool_parameters.cc vin_policy.cc
  DEPS nbv_mapping nbv_oracle nbv_oracle_job nbv_vin nbv_vin_net nbv_viz nlohmann_json::nlohmann_json)

nbv_add_executable(nbv_rollout SOURCES nbv_rollout_main.cc DEPS nbv_planner CLI11::CLI11)
# nbv_view lives here because a page can hold rollouts, which it replays with the planner.
nbv_add_executable(nbv_view SOURCES nbv_view_main.cc DEPS nbv_planner CLI11::CLI11)

nbv_add_test(nbv_planner_test SOURCES capture_test.cc episode_test.cc focus_test.cc reconstruction_metrics_test.cc
  DEPS nbv_planner nbv_synthetic_scene)
