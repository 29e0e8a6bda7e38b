# SPDX-License-Identifier: Apache-2.0
# Benchmarks: executables that print figures; never run as tests.
nbv_add_executable(nbv_bench_oracle SOURCES oracle_bench.cc DEPS nbv_oracle nbv_scene_gen CLI11::CLI11 embree)
nbv_add_executable(nbv_bench_vin SOURCES vin_bench.cc DEPS nbv_vin_net nbv_oracle nbv_scene_gen CLI11::CLI11)
nbv_add_executable(nbv_bench_store SOURCES store_bench.cc DEPS nbv_store CLI11::CLI11)
# PCL (KdTreeFLANN) against the project's k-d tree, the point filters, PCD against PLY.
nbv_add_executable(nbv_bench_points SOURCES point_cloud_bench.cc
  DEPS nbv_aria nbv_oracle nbv_point_cloud_io nbv_scene_gen CLI11::CLI11)
target_include_directories(nbv_bench_points SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(nbv_bench_points PRIVATE ${PCL_KDTREE_LIBRARY} ${PCL_COMMON_LIBRARY})
# RSS of every pipeline component while it labels many snippets (memory at scale).
nbv_add_executable(nbv_bench_memory SOURCES memory_bench.cc DEPS nbv_viz CLI11::CLI11)
target_compile_definitions(nbv_bench_memory PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Live guidance at 10 Hz through DDS: latency, dropped updates, CPU and RSS per process, and the
# page's stale and recovery times around faults (cpp-httplib reads guidance_server's /state).
nbv_add_executable(nbv_bench_guidance SOURCES guidance_bench.cc
  DEPS nbv_components_vin nbv_viz CLI11::CLI11 nlohmann_json::nlohmann_json PkgConfig::CPP_HTTPLIB)
target_compile_definitions(nbv_bench_guidance PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
# Clearance for the point rules: mapping::PointMap against DynamicEDT3D (OctoMap's distance map,
# Debian's libdynamicedt3d-dev; only this bench links it: docs/guidance.md says why).
find_package(octomap REQUIRED)
find_package(dynamicEDT3D REQUIRED)
nbv_add_executable(nbv_bench_clearance SOURCES clearance_bench.cc
  DEPS nbv_mapping nbv_aria nbv_oracle nbv_scene_gen CLI11::CLI11)
target_include_directories(nbv_bench_clearance SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS}
  ${DYNAMICEDT3D_INCLUDE_DIRS})
target_link_libraries(nbv_bench_clearance PRIVATE ${DYNAMICEDT3D_LIBRARIES} ${OCTOMAP_LIBRARIES})
