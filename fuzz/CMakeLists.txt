# SPDX-License-Identifier: Apache-2.0
# libFuzzer harnesses of the readers of outside data (docs/fuzzing.md): built only in a clang build
# configured with -DNBV_FUZZ=ON (fuzz/run_fuzzers.sh makes one in build-fuzz/), where every
# library is compiled with ASan, UBSan and libFuzzer's coverage.
set(NBV_FUZZ_READERS
    ply trajectory_csv points_csv points_csv_gz observations_csv calibration_json calibration_jsonl
    npy npy_zst pth tar store_manifest store_index yaml)
add_custom_target(nbv_fuzzers)
foreach(reader ${NBV_FUZZ_READERS})
  add_executable(nbv_fuzz_${reader} reader_fuzzer.cc)
  target_compile_definitions(nbv_fuzz_${reader}
    PRIVATE NBV_FUZZ_READER="${reader}" NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
  target_link_libraries(nbv_fuzz_${reader} PRIVATE nbv_aria nbv_store)
  target_link_options(nbv_fuzz_${reader} PRIVATE -fsanitize=fuzzer)
  add_dependencies(nbv_fuzzers nbv_fuzz_${reader})
endforeach()

# The conversions of received IDL samples: a structured harness of its own (not a file reader).
add_executable(nbv_fuzz_messages message_fuzzer.cc)
target_link_libraries(nbv_fuzz_messages PRIVATE nbv_messages)
target_link_options(nbv_fuzz_messages PRIVATE -fsanitize=fuzzer)
add_dependencies(nbv_fuzzers nbv_fuzz_messages)
