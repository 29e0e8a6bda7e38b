# SPDX-License-Identifier: Apache-2.0
# Only this folder includes <dds/dds.h>. One library per sub-folder, bottom up:
#   dds/            nbv_dds                the RAII Cyclone wrapper and the QoS profiles; knows no project type
#   runtime/        nbv_component_runtime  parameters, logs, heartbeat, shutdown, Publisher, message
#                                          storage, the topic table and registry, snippet keys and joins,
#                                          RunComponentMain / RunContainerMain
#   messages/       nbv_messages           IDL <-> library conversions (the one place they meet); nbv_topic
#                                          (its `focus` converts an entity to nbv/focus)
#   nodes/          nbv_components         the labeling nodes and their executables
#   vin_scorer/     nbv_components_vin     the VIN scorer node (LibTorch)
#   view_executor/  nbv_components_planner view_executor, the closed loop's capture (above planner/)
#   guidance_server/ nbv_components_guidance the live guidance page (cpp-httplib, three.js)
#   launch/         nbv_launch_description the launch file model; nbv_launch
# nbv_container (this folder) runs the nodes of several sub-folders in one process.
nbv_add_library(dds SOURCES dds/dds.cc dds/qos_profiles.cc DEPS CycloneDDS::ddsc)
nbv_add_library(component_runtime
  SOURCES runtime/message_storage.cc runtime/pipeline_topics.cc runtime/runtime.cc runtime/topic_registry.cc
  DEPS nbv_dds nbv_idl nbv_util)
target_link_libraries(nbv_component_runtime PRIVATE CLI11::CLI11)
nbv_add_library(messages SOURCES messages/conversions.cc DEPS nbv_component_runtime nbv_oracle)
nbv_add_library(components
  SOURCES nodes/candidate_generator_node.cc nodes/dataset_source.cc nodes/mesh_oracle_node.cc
          nodes/sensor_replay_node.cc nodes/store_replay_node.cc nodes/store_writer_node.cc
          nodes/worker_pool.cc
  DEPS nbv_messages nbv_dataset nbv_mapping)
nbv_add_library(components_vin SOURCES vin_scorer/next_view_message.cc vin_scorer/vin_scorer_node.cc
  DEPS nbv_guidance nbv_messages nbv_vin_net)

foreach(component sensor_replay candidate_generator mesh_oracle store_writer store_replay)
  nbv_add_executable(${component} SOURCES nodes/${component}_main.cc DEPS nbv_components)
endforeach()
nbv_add_library(components_planner SOURCES view_executor/view_executor_node.cc DEPS nbv_messages nbv_planner)
nbv_add_executable(vin_scorer SOURCES vin_scorer/vin_scorer_main.cc DEPS nbv_components_vin)

# The guidance page's files are compiled in (as viz/'s viewer); three.js is served from Debian's
# libjs-three (NBV_THREE_JS_DIR, found by viz/).
foreach(asset html js)
  string(TOUPPER ${asset} name)
  set(path ${CMAKE_CURRENT_SOURCE_DIR}/guidance_server/web/guidance.${asset})
  file(READ ${path} NBV_GUIDANCE_${name})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
endforeach()
configure_file(guidance_server/guidance_page.cc.in ${CMAKE_CURRENT_BINARY_DIR}/guidance_page.cc @ONLY)
nbv_add_library(components_guidance
  SOURCES guidance_server/guidance_server_node.cc guidance_server/guidance_state.cc
          ${CMAKE_CURRENT_BINARY_DIR}/guidance_page.cc
  DEPS nbv_components_vin)
# cpp-httplib is private: only guidance_server_node.cc includes it. Debian builds it as a library
# with TLS and compression on; pkg-config carries the defines its class layout depends on.
find_package(PkgConfig REQUIRED)
pkg_check_modules(CPP_HTTPLIB REQUIRED IMPORTED_TARGET GLOBAL cpp-httplib)
target_link_libraries(nbv_components_guidance PRIVATE PkgConfig::CPP_HTTPLIB)
nbv_add_executable(guidance_server SOURCES guidance_server/guidance_server_main.cc DEPS nbv_components_guidance)
nbv_add_executable(view_executor SOURCES view_executor/view_executor_main.cc DEPS nbv_components_planner)
nbv_add_executable(nbv_container SOURCES nbv_container_main.cc DEPS nbv_components nbv_components_vin)
nbv_add_executable(nbv_topic SOURCES messages/nbv_topic_main.cc DEPS nbv_messages CLI11::CLI11)
# The documented example of a score subscriber (docs/pipeline.md, "Subscribing to the scores").
nbv_add_executable(next_view_listener SOURCES examples/next_view_listener.cc DEPS nbv_messages nbv_vin)

nbv_add_library(launch_description SOURCES launch/launch_description.cc DEPS nbv_util)
target_link_libraries(nbv_launch_description PRIVATE yaml-cpp)
nbv_add_executable(nbv_launch SOURCES launch/nbv_launch_main.cc DEPS nbv_launch_description CLI11::CLI11)

nbv_add_test(nbv_components_test
  SOURCES messages/conversions_test.cc runtime/runtime_test.cc runtime/snippet_join_test.cc
          nodes/dataset_source_test.cc nodes/worker_pool_test.cc guidance_server/guidance_state_test.cc
  DEPS nbv_components nbv_components_guidance nbv_dds_test_support nbv_fake_sample)
target_compile_definitions(nbv_components_test PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
