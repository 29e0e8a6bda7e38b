# SPDX-License-Identifier: Apache-2.0
# Labeled snippets as store samples: the layer that knows both the labels (oracle/, vin/ features)
# and the storage format (store/), so that neither of those depends on the other.
nbv_add_library(dataset
  SOURCES labeled_sample.cc train_bins.cc
  DEPS nbv_oracle nbv_vin nbv_store nlohmann_json::nlohmann_json)

nbv_add_test(nbv_dataset_test
  SOURCES labeled_sample_test.cc
  DEPS nbv_dataset nbv_synthetic_scene)
