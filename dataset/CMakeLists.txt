# SPDX-License-Identifier: Apache-2.0
# Labeled snippets as store samples: the layer that knows both the labels (oracle/, vin/ features)
# and the storage format (store/), so that neither of those depends on the other.
nbv_add_library(dataset
  SOURCES labeled_sample.cc train_bins.cc
  DEPS nbv_oracle nbv_vin nbv_store nlohmann_json::nlohmann_json)

# `nbv_store export`: a library of its own because PCD output loads PCL's io (and VTK), which the
# components that link nbv_dataset do not need.
# export/: a stored sample as files for outside tools, and nbv_store, whose export and fit-bins
# commands need it and dataset/ (its info and verify need only store/).
nbv_add_library(sample_export SOURCES export/sample_export.cc DEPS nbv_dataset nbv_point_cloud_io)
# The library is nbv_store, so the tool's target has another name but the same file name.
nbv_add_executable(nbv_store_tool SOURCES export/nbv_store_main.cc DEPS nbv_dataset nbv_sample_export CLI11::CLI11)
set_target_properties(nbv_store_tool PROPERTIES OUTPUT_NAME nbv_store)

nbv_add_test(nbv_dataset_test
  SOURCES labeled_sample_test.cc
  DEPS nbv_dataset nbv_synthetic_scene)
