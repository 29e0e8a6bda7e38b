# SPDX-License-Identifier: Apache-2.0
nbv_add_library(geometry
  SOURCES camera_model.cc mesh_raycaster.cc ply_io.cc point_triangle.cc rig_frames.cc triangle_mesh.cc
  DEPS nbv_util Eigen3::Eigen)
# Embree is private: only mesh_raycaster.cc includes it.
target_link_libraries(nbv_geometry PRIVATE embree)

nbv_add_test(nbv_geometry_test
  SOURCES camera_model_test.cc mesh_raycaster_test.cc ply_io_test.cc point_triangle_test.cc
          rig_frames_test.cc rigid3d_test.cc
  DEPS nbv_geometry nbv_test_support)
