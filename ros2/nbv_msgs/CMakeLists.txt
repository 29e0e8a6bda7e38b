# SPDX-License-Identifier: Apache-2.0
# A ROS 2 interface package, built by colcon in a ROS 2 workspace (not by the nbv build): copy or
# link this folder into <workspace>/src and run `colcon build --packages-select nbv_msgs`.
cmake_minimum_required(VERSION 3.8)
project(nbv_msgs)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

file(GLOB messages RELATIVE ${CMAKE_CURRENT_SOURCE_DIR} msg/*.msg)
rosidl_generate_interfaces(${PROJECT_NAME} ${messages})

ament_package()
