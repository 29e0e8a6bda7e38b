# SPDX-License-Identifier: Apache-2.0
# The VIN scorer (paper VII): its parameter-free inputs (no LibTorch) and the network (LibTorch, in
# its own library so that nothing else compiles against torch).
nbv_add_library(vin SOURCES metrics.cc vin_features.cc DEPS nbv_aria nbv_geometry)
nbv_add_library(vin_model SOURCES vin_model.cc DEPS ${TORCH_LIBRARIES})

nbv_add_test(nbv_vin_test SOURCES metrics_test.cc vin_features_test.cc vin_model_test.cc DEPS nbv_vin nbv_vin_model nbv_test_support)
