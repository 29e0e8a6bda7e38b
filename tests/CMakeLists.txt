# SPDX-License-Identifier: Apache-2.0
add_library(nbv_catch_main STATIC support/catch_main.cc)
target_link_libraries(nbv_catch_main PUBLIC Catch2::Catch2)

add_library(nbv_test_support STATIC support/child_process.cc support/temp_dir.cc)
target_include_directories(nbv_test_support PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nbv_test_support PUBLIC nbv_util)

add_library(nbv_aria_fixtures STATIC support/aria_fixtures.cc)
target_link_libraries(nbv_aria_fixtures PUBLIC nbv_test_support nbv_geometry)

add_library(nbv_figure_check STATIC support/figure_check.cc)
target_include_directories(nbv_figure_check PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nbv_figure_check PUBLIC Catch2::Catch2 PRIVATE opencv_core opencv_imgcodecs)

add_library(nbv_synthetic_scene STATIC support/synthetic_scene.cc)
target_link_libraries(nbv_synthetic_scene PUBLIC nbv_test_support nbv_scene_gen)

nbv_add_test(nbv_cli_test
  SOURCES atek_cli_test.cc nbv_label_cli_test.cc nbv_rollout_cli_test.cc nbv_scene_cli_test.cc
          point_cloud_cli_test.cc
  DEPS nbv_aria_fixtures nbv_figure_check nbv_synthetic_scene nlohmann_json::nlohmann_json)
# PCL's reader checks the PCD files the tools write.
target_include_directories(nbv_cli_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(nbv_cli_test PRIVATE ${PCL_IO_LIBRARY} ${PCL_COMMON_LIBRARY})
# The ATEK test runs tests/support/write_atek_shards.py (Debian's python3-torch and python3-pil).
target_compile_definitions(nbv_cli_test PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(nbv_cli_test nbv_scene nbv_label nbv_rollout nbv_store_tool)

# Pages of nbv_view opened in headless Chromium; OpenCV reads the screenshots.
nbv_add_test(nbv_view_test SOURCES nbv_view_test.cc
  DEPS nbv_synthetic_scene nlohmann_json::nlohmann_json opencv_core opencv_imgcodecs)
add_dependencies(nbv_view_test nbv_view nbv_label nbv_rollout)

add_library(nbv_fake_sample STATIC support/fake_sample.cc)
target_link_libraries(nbv_fake_sample PUBLIC nbv_test_support nbv_dataset)

add_executable(store_writer_child store_writer_child.cc)
target_link_libraries(store_writer_child PRIVATE nbv_fake_sample)
set_target_properties(store_writer_child PROPERTIES RUNTIME_OUTPUT_DIRECTORY ${CMAKE_BINARY_DIR}/tests)

nbv_add_test(nbv_store_crash_test SOURCES store_crash_test.cc DEPS nbv_fake_sample)
add_dependencies(nbv_store_crash_test store_writer_child)

add_test(NAME "python store reader example reads a store built by nbv_label --store"
         COMMAND bash ${CMAKE_CURRENT_SOURCE_DIR}/python_store_reader_test.sh ${CMAKE_BINARY_DIR}/bin ${PROJECT_SOURCE_DIR})

# Debian's python3-rosidl translates ros2/nbv_msgs/msg/*.msg to IDL; the types must equal idl/nbv.idl.
add_test(NAME "ROS 2 nbv_msgs .msg files translate to the types and keys of idl/nbv.idl"
         COMMAND /usr/bin/python3 ${CMAKE_CURRENT_SOURCE_DIR}/ros2_msgs_test.py ${PROJECT_SOURCE_DIR})

# DDS test processes: isolation (domain, tag, loopback config) and process helpers.
add_library(nbv_dds_test_support STATIC support/dds_processes.cc)
target_link_libraries(nbv_dds_test_support PUBLIC nbv_test_support)
target_compile_definitions(nbv_dds_test_support PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")

# The DDS pipeline tests' scenes and reference store (built once per test process).
add_library(nbv_pipeline_fixture STATIC support/pipeline_fixture.cc)
target_link_libraries(nbv_pipeline_fixture PUBLIC nbv_synthetic_scene nbv_store Catch2::Catch2)

add_library(nbv_vin_reference STATIC support/vin_reference.cc)
target_include_directories(nbv_vin_reference PUBLIC ${PROJECT_SOURCE_DIR})
target_link_libraries(nbv_vin_reference PRIVATE nbv_vin_net)

nbv_add_test(nbv_dds_pipeline_test SOURCES dds_pipeline_test.cc
  DEPS nbv_pipeline_fixture nbv_dds_test_support nbv_vin_reference nlohmann_json::nlohmann_json)
target_compile_definitions(nbv_dds_pipeline_test PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(nbv_dds_pipeline_test sensor_replay candidate_generator mesh_oracle store_writer nbv_container nbv_launch nbv_label vin_scorer nbv_vin_tool nbv_topic)

# Mesh-free guidance over DDS against nbv_guide (links vin_scorer's library for the NextView
# conversion, and with it LibTorch).
nbv_add_test(nbv_guidance_dds_test SOURCES guidance_test.cc
  DEPS nbv_components_vin nbv_dds_test_support nbv_synthetic_scene nlohmann_json::nlohmann_json
       PkgConfig::CPP_HTTPLIB)
add_dependencies(nbv_guidance_dds_test sensor_replay candidate_generator vin_scorer guidance_server nbv_guide nbv_scene nbv_sim)

# Across simulated hosts (network namespaces; skipped, exit 77, without CAP_NET_ADMIN).
nbv_add_test(nbv_multi_host_test SOURCES multi_host_test.cc DEPS nbv_pipeline_fixture nbv_dds_test_support nlohmann_json::nlohmann_json)
target_compile_definitions(nbv_multi_host_test PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
add_dependencies(nbv_multi_host_test sensor_replay candidate_generator mesh_oracle store_writer nbv_label nbv_topic)

nbv_add_test(nbv_closed_loop_test SOURCES closed_loop_test.cc DEPS nbv_aria nbv_synthetic_scene nbv_dds_test_support nlohmann_json::nlohmann_json)
add_dependencies(nbv_closed_loop_test sensor_replay candidate_generator vin_scorer view_executor nbv_rollout nbv_topic)

nbv_add_test(nbv_launch_test SOURCES nbv_launch_test.cc DEPS nbv_test_support nbv_launch_description)
add_dependencies(nbv_launch_test nbv_launch)
