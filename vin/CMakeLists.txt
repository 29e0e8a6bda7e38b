# SPDX-License-Identifier: Apache-2.0
# The VIN scorer (paper VII), split by job:
#  nbv_vin           parameter-free inputs and metrics (no LibTorch);
#  nbv_vin_net       inference: the network (vin_model), features to tensors (vin_inputs), the run
#                    directory (vin_run) and the online scorer; what vin_scorer links;
#  nbv_vin_training  training and evaluation on a store (above dataset/).
# Only the last two compile against torch.
nbv_add_library(vin SOURCES metrics.cc view_heuristics.cc vin_features.cc DEPS nbv_aria nbv_geometry)
nbv_add_library(vin_net
  SOURCES vin_inputs.cc vin_model.cc vin_run.cc vin_scorer.cc
  DEPS nbv_vin nbv_oracle nlohmann_json::nlohmann_json ${TORCH_LIBRARIES})
nbv_add_library(vin_training SOURCES vin_evaluation.cc vin_training.cc DEPS nbv_vin_net nbv_dataset nbv_viz)

# The library is nbv_vin, so the tool's target has another name but the same file name.
nbv_add_executable(nbv_vin_tool SOURCES nbv_vin_main.cc DEPS nbv_vin_training CLI11::CLI11)
set_target_properties(nbv_vin_tool PROPERTIES OUTPUT_NAME nbv_vin)

nbv_add_test(nbv_vin_test SOURCES metrics_test.cc view_heuristics_test.cc vin_features_test.cc vin_model_test.cc vin_training_test.cc
  DEPS nbv_vin nbv_vin_training nbv_fake_sample nbv_synthetic_scene)
target_compile_definitions(nbv_vin_net PRIVATE NBV_DEFAULT_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models/default")
