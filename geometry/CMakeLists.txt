# SPDX-License-Identifier: Apache-2.0
nbv_add_library(geometry
  SOURCES camera_model.cc ply_io.cc rig_frames.cc triangle_mesh.cc
  DEPS nbv_util Eigen3::Eigen)

nbv_add_test(nbv_geometry_test
  SOURCES camera_model_test.cc ply_io_test.cc rig_frames_test.cc rigid3d_test.cc
  DEPS nbv_geometry nbv_test_support)
