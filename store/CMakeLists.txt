# SPDX-License-Identifier: Apache-2.0
nbv_add_library(store
  SOURCES sample.cc sample_schema.cc store_info.cc store_options.cc store_reader.cc store_verify.cc store_writer.cc
  DEPS nbv_geometry nlohmann_json::nlohmann_json)

nbv_add_test(nbv_store_test SOURCES store_test.cc DEPS nbv_store nbv_fake_sample)
