# SPDX-License-Identifier: Apache-2.0
# Benchmarks: executables that print figures; never run as tests.
nbv_add_executable(nbv_bench_oracle SOURCES oracle_bench.cc DEPS nbv_oracle nbv_scene_gen CLI11::CLI11)
nbv_add_executable(nbv_bench_vin SOURCES vin_bench.cc DEPS nbv_vin_net nbv_oracle nbv_scene_gen CLI11::CLI11)
nbv_add_executable(nbv_bench_store SOURCES store_bench.cc DEPS nbv_store CLI11::CLI11)
