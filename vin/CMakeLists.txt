# SPDX-License-Identifier: Apache-2.0
# The VIN scorer (paper VII): its parameter-free inputs and metrics (no LibTorch), and the network and
# its training (LibTorch, in their own library so that nothing else compiles against torch).
nbv_add_library(vin SOURCES metrics.cc vin_features.cc DEPS nbv_aria nbv_geometry)
nbv_add_library(vin_model SOURCES vin_evaluation.cc vin_model.cc vin_scorer.cc vin_training.cc DEPS nbv_vin nbv_store nbv_viz ${TORCH_LIBRARIES})

# The library is nbv_vin, so the tool's target has another name but the same file name.
nbv_add_executable(nbv_vin_tool SOURCES nbv_vin_main.cc DEPS nbv_vin_model CLI11::CLI11)
set_target_properties(nbv_vin_tool PROPERTIES OUTPUT_NAME nbv_vin)

nbv_add_test(nbv_vin_test SOURCES metrics_test.cc vin_features_test.cc vin_model_test.cc vin_training_test.cc
  DEPS nbv_vin nbv_vin_model nbv_fake_sample)
target_compile_definitions(nbv_vin_model PRIVATE NBV_DEFAULT_MODEL_DIR="${CMAKE_CURRENT_SOURCE_DIR}/models/default")
