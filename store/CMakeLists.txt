# SPDX-License-Identifier: Apache-2.0
nbv_add_library(store
  SOURCES sample.cc sample_schema.cc store_info.cc store_options.cc store_reader.cc store_verify.cc store_writer.cc
  DEPS nbv_geometry nlohmann_json::nlohmann_json)

# The library is nbv_store, so the tool's target has another name but the same file name.
nbv_add_executable(nbv_store_tool SOURCES nbv_store_main.cc DEPS nbv_dataset nbv_sample_export CLI11::CLI11)
set_target_properties(nbv_store_tool PROPERTIES OUTPUT_NAME nbv_store)

nbv_add_test(nbv_store_test SOURCES store_test.cc DEPS nbv_store nbv_fake_sample)
