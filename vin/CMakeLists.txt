# SPDX-License-Identifier: Apache-2.0
# The VIN scorer (paper VII), one library per sub-folder, split by job:
#  features/  nbv_vin           parameter-free inputs and ranking metrics (no LibTorch);
#  net/       nbv_vin_net       inference: the network (vin_model), features to tensors (vin_inputs),
#                               an entity model's inputs (entity_features: the oracle's box views),
#                               the run directory (vin_run), runs and ensembles for inference
#                               (trained_model) and the online scorer; what vin_scorer links;
#  training/  nbv_vin_training  training and evaluation on a store (above dataset/); nbv_vin.
# Only the last two compile against torch.
nbv_add_library(vin SOURCES features/ranking_metrics.cc features/view_heuristics.cc features/vin_features.cc DEPS nbv_aria nbv_geometry)
nbv_add_library(vin_net
  SOURCES net/entity_features.cc net/vin_inputs.cc net/trained_model.cc net/vin_model.cc net/vin_run.cc net/vin_scorer.cc
  DEPS nbv_vin nbv_oracle nlohmann_json::nlohmann_json ${TORCH_LIBRARIES})
nbv_add_library(vin_training SOURCES training/threshold_losses.cc training/vin_evaluation.cc training/vin_sweep.cc training/vin_training.cc DEPS nbv_vin_net nbv_dataset nbv_viz)
target_link_libraries(nbv_vin_training PRIVATE yaml-cpp)  # the sweep's space file (vin_sweep.cc)

# The library is nbv_vin, so the tool's target has another name but the same file name.
nbv_add_executable(nbv_vin_tool SOURCES training/nbv_vin_main.cc DEPS nbv_vin_training CLI11::CLI11)
set_target_properties(nbv_vin_tool PROPERTIES OUTPUT_NAME nbv_vin)

nbv_add_test(nbv_vin_test
  SOURCES features/ranking_metrics_test.cc features/view_heuristics_test.cc features/vin_features_test.cc
          net/entity_features_test.cc net/trained_model_test.cc net/vin_model_reference_test.cc net/vin_model_test.cc training/threshold_losses_test.cc
          training/vin_sweep_test.cc training/vin_training_test.cc
  DEPS nbv_vin nbv_vin_training nbv_fake_sample nbv_figure_check nbv_synthetic_scene)
target_compile_definitions(nbv_vin_net PRIVATE NBV_DEFAULT_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models/default"
                                               NBV_ENTITY_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models/entity")
