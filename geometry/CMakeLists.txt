# SPDX-License-Identifier: Apache-2.0
nbv_add_library(geometry
  SOURCES camera_model.cc mesh_raycaster.cc ply_io.cc point_triangle.cc rig_frames.cc triangle_mesh.cc
  DEPS nbv_util Eigen3::Eigen)
# Embree is private: only mesh_raycaster.cc includes it.
target_link_libraries(nbv_geometry PRIVATE embree)

# PCD output through PCL's io (which loads VTK): a library of its own, linked only by the tools
# that write point clouds, never by the components.
nbv_add_library(point_cloud_io SOURCES point_cloud_io/point_cloud_io.cc DEPS nbv_geometry)
target_include_directories(nbv_point_cloud_io SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(nbv_point_cloud_io PRIVATE ${PCL_IO_LIBRARY} ${PCL_COMMON_LIBRARY})

nbv_add_test(nbv_geometry_test
  SOURCES camera_model_test.cc mesh_raycaster_test.cc ply_io_test.cc point_cloud_io/point_cloud_io_test.cc
          point_triangle_test.cc rig_frames_test.cc rigid3d_test.cc
  DEPS nbv_geometry nbv_point_cloud_io nbv_test_support)
target_include_directories(nbv_geometry_test SYSTEM PRIVATE ${PCL_INCLUDE_DIRS})
target_link_libraries(nbv_geometry_test PRIVATE ${PCL_IO_LIBRARY} ${PCL_COMMON_LIBRARY})
