# SPDX-License-Identifier: Apache-2.0
# The device's own map of a recording (an OctoMap of its semi-dense points) and the candidate
# rules that prune against it where there is no GT mesh. OctoMap is private: only point_map.cc
# includes it.
find_package(octomap REQUIRED)
nbv_add_library(mapping SOURCES point_map.cc point_rules.cc DEPS nbv_oracle)
target_include_directories(nbv_mapping SYSTEM PRIVATE ${OCTOMAP_INCLUDE_DIRS})
target_link_libraries(nbv_mapping PRIVATE ${OCTOMAP_LIBRARIES})

nbv_add_test(nbv_mapping_test SOURCES point_map_test.cc DEPS nbv_mapping nbv_synthetic_scene)
