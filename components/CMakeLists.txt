# SPDX-License-Identifier: Apache-2.0
# Only this folder includes <dds/dds.h>. Libraries, bottom up:
#   nbv_dds                the RAII Cyclone wrapper and the QoS profiles; knows no project type
#   nbv_component_runtime  parameters, logs, heartbeat, shutdown, Publisher, message storage, the
#                          topic table and registry, RunComponentMain / RunContainerMain
#   nbv_messages           IDL <-> library conversions (the one place they meet)
#   nbv_components         the labeling nodes; nbv_components_vin the VIN scorer node (LibTorch)
#   nbv_components_planner view_executor, the closed loop's capture (above planner/)
nbv_add_library(dds SOURCES dds/dds.cc dds/qos_profiles.cc DEPS CycloneDDS::ddsc)
nbv_add_library(component_runtime
  SOURCES message_storage.cc pipeline_topics.cc runtime.cc topic_registry.cc
  DEPS nbv_dds nbv_idl nbv_util)
target_link_libraries(nbv_component_runtime PRIVATE CLI11::CLI11)
nbv_add_library(messages SOURCES conversions.cc DEPS nbv_component_runtime nbv_oracle)
nbv_add_library(components
  SOURCES candidate_generator_node.cc dataset_source.cc mesh_oracle_node.cc sensor_replay_node.cc
          store_replay_node.cc store_writer_node.cc worker_pool.cc
  DEPS nbv_messages nbv_dataset)
nbv_add_library(components_vin SOURCES vin_scorer_node.cc DEPS nbv_messages nbv_vin_net)

foreach(component sensor_replay candidate_generator mesh_oracle store_writer store_replay)
  nbv_add_executable(${component} SOURCES ${component}_main.cc DEPS nbv_components)
endforeach()
nbv_add_library(components_planner SOURCES view_executor_node.cc DEPS nbv_messages nbv_planner)
nbv_add_executable(vin_scorer SOURCES vin_scorer_main.cc DEPS nbv_components_vin)
nbv_add_executable(view_executor SOURCES view_executor_main.cc DEPS nbv_components_planner)
nbv_add_executable(nbv_container SOURCES nbv_container_main.cc DEPS nbv_components nbv_components_vin)
nbv_add_executable(nbv_topic SOURCES nbv_topic.cc DEPS nbv_component_runtime CLI11::CLI11)
# The documented example of a score subscriber (docs/pipeline.md, "Subscribing to the scores").
nbv_add_executable(next_view_listener SOURCES examples/next_view_listener.cc DEPS nbv_messages nbv_vin)

nbv_add_library(launch_description SOURCES launch/launch_description.cc DEPS nbv_util)
target_link_libraries(nbv_launch_description PRIVATE yaml-cpp)
nbv_add_executable(nbv_launch SOURCES launch/nbv_launch.cc DEPS nbv_launch_description CLI11::CLI11)

nbv_add_test(nbv_components_test
  SOURCES conversions_test.cc runtime_test.cc snippet_join_test.cc worker_pool_test.cc
  DEPS nbv_components nbv_fake_sample)
target_compile_definitions(nbv_components_test PRIVATE NBV_SOURCE_DIR="${PROJECT_SOURCE_DIR}")
