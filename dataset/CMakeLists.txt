# SPDX-License-Identifier: Apache-2.0
# Labeled snippets as store samples: the layer that knows both the labels (oracle/, vin/ features)
# and the storage format (store/), so that neither of those depends on the other.
nbv_add_library(dataset
  SOURCES labeled_sample.cc train_bins.cc
  DEPS nbv_oracle nbv_vin nbv_store nlohmann_json::nlohmann_json)

# `nbv_store export`: a library of its own because PCD output loads PCL's io (and VTK), which the
# components that link nbv_dataset do not need.
nbv_add_library(sample_export SOURCES sample_export.cc DEPS nbv_dataset nbv_point_cloud_io)

nbv_add_test(nbv_dataset_test
  SOURCES labeled_sample_test.cc
  DEPS nbv_dataset nbv_synthetic_scene)
