# SPDX-License-Identifier: Apache-2.0
# The browser viewer's files (viz/web/) are compiled in, so that a page can be written from any
# machine that has the binary and Debian's libjs-three (docs/viewer.md).
foreach(asset html js css)
  string(TOUPPER ${asset} name)
  set(path ${CMAKE_CURRENT_SOURCE_DIR}/web/viewer.${asset})
  file(READ ${path} NBV_VIEWER_${name})
  set_property(DIRECTORY APPEND PROPERTY CMAKE_CONFIGURE_DEPENDS ${path})
endforeach()
configure_file(viewer_assets.cc.in ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc @ONLY)

find_path(NBV_THREE_JS_DIR build/three.min.js PATHS /usr/share/javascript/three NO_DEFAULT_PATH)
if(NOT NBV_THREE_JS_DIR OR NOT EXISTS ${NBV_THREE_JS_DIR}/examples/js/controls/OrbitControls.js)
  message(FATAL_ERROR "three.js not found in /usr/share/javascript/three: install Debian's libjs-three "
                      "(bash bringup/install.sh does)")
endif()

nbv_add_library(viz
  SOURCES charts.cc png.cc top_view.cc viewer_page.cc ${CMAKE_CURRENT_BINARY_DIR}/viewer_assets.cc
  DEPS nbv_geometry nlohmann_json::nlohmann_json)
target_compile_definitions(nbv_viz PRIVATE NBV_THREE_JS_DIR="${NBV_THREE_JS_DIR}")
# OpenCV is private: only viz/*.cc and scene_gen/depth_images.cc include it.
target_link_libraries(nbv_viz PRIVATE opencv_core opencv_imgproc opencv_imgcodecs)
