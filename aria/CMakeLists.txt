# SPDX-License-Identifier: Apache-2.0
nbv_add_library(aria
  SOURCES atek.cc calibration.cc entities.cc mps_export.cc point_filter.cc scene.cc scene_info.cc semidense.cc snippetizer.cc
          trajectory.cc
  DEPS nbv_geometry nlohmann_json::nlohmann_json)
# PCL's filters are private: only point_filter.cc includes them (no VTK: libpcl_io is not linked).
target_include_directories(nbv_aria SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(nbv_aria PRIVATE yaml-cpp ${PCL_FILTERS_LIBRARY} ${PCL_SEARCH_LIBRARY}
  ${PCL_KDTREE_LIBRARY} ${PCL_COMMON_LIBRARY})

nbv_add_executable(nbv_scene SOURCES nbv_scene_main.cc DEPS nbv_aria nbv_point_cloud_io nbv_viz CLI11::CLI11)

nbv_add_test(nbv_aria_test
  SOURCES calibration_test.cc entities_test.cc mps_export_test.cc point_filter_test.cc readers_test.cc snippetizer_test.cc
  DEPS nbv_aria nbv_aria_fixtures)
