# SPDX-License-Identifier: Apache-2.0
# Only this folder includes <dds/dds.h>: the DDS wrapper, the IDL conversions and the components.
nbv_add_library(components_dds
  SOURCES conversions.cc dds/dds.cc dds/qos_profiles.cc pipeline_topics.cc runtime.cc topic_registry.cc
  DEPS nbv_idl nbv_oracle CLI11::CLI11)

foreach(component sensor_replay candidate_generator mesh_oracle store_writer)
  nbv_add_executable(${component} SOURCES ${component}.cc DEPS nbv_components_dds)
endforeach()
target_link_libraries(store_writer PRIVATE nbv_store)
nbv_add_executable(nbv_topic SOURCES nbv_topic.cc DEPS nbv_components_dds)

nbv_add_library(launch_description SOURCES launch/launch_description.cc DEPS nbv_util)
target_link_libraries(nbv_launch_description PRIVATE yaml-cpp)
nbv_add_executable(nbv_launch SOURCES launch/nbv_launch.cc DEPS nbv_launch_description CLI11::CLI11)

nbv_add_test(nbv_components_test SOURCES conversions_test.cc DEPS nbv_components_dds nbv_fake_sample)
nbv_add_executable(vin_scorer SOURCES vin_scorer.cc DEPS nbv_components_dds nbv_vin_model)
# The documented example of a score subscriber (docs/pipeline.md, "Subscribing to the scores").
nbv_add_executable(next_view_listener SOURCES examples/next_view_listener.cc DEPS nbv_components_dds)
