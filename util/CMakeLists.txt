# SPDX-License-Identifier: Apache-2.0
nbv_add_library(util
  SOURCES atomic_file.cc csv_reader.cc line_reader.cc
  DEPS ZLIB::ZLIB)

nbv_add_test(nbv_util_test
  SOURCES csv_reader_test.cc atomic_file_test.cc
  DEPS nbv_util nbv_test_support)
