# SPDX-License-Identifier: Apache-2.0
nbv_add_library(viz SOURCES charts.cc top_view.cc DEPS nbv_geometry)
# OpenCV is private: only viz/*.cc and scene_gen/depth_images.cc include it.
target_link_libraries(nbv_viz PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
