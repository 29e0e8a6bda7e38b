# SPDX-License-Identifier: Apache-2.0
# The VIN scorer (paper VII). So far: its parameter-free inputs, which need no LibTorch.
nbv_add_library(vin SOURCES vin_features.cc DEPS nbv_aria nbv_geometry)

nbv_add_test(nbv_vin_test SOURCES vin_features_test.cc DEPS nbv_vin nbv_test_support)
