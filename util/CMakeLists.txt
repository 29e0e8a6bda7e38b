# SPDX-License-Identifier: Apache-2.0
nbv_add_library(util
  SOURCES allocator.cc atomic_file.cc csv_reader.cc file_lock.cc index_range.cc line_reader.cc npy.cc parameters.cc sha256.cc statistics.cc
          pth.cc tar_io.cc yaml_file.cc zstd_codec.cc
  DEPS ZLIB::ZLIB)
# yaml-cpp, libarchive and zstd are private: only parameters.cc, yaml_file.cc, tar_io.cc and
# zstd_codec.cc include them (and the consumers of yaml_file.h, which link yaml-cpp themselves).
find_package(LibArchive REQUIRED)
target_link_libraries(nbv_util PRIVATE yaml-cpp OpenSSL::Crypto LibArchive::LibArchive zstd::libzstd_shared)

nbv_add_test(nbv_util_test
  SOURCES atomic_file_test.cc csv_reader_test.cc npy_test.cc parallel_test.cc options_check_test.cc parameters_test.cc pth_test.cc random_test.cc sha256_test.cc statistics_test.cc zstd_codec_test.cc
  DEPS nbv_util nbv_test_support)
