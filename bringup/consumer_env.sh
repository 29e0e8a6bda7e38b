# SPDX-License-Identifier: Apache-2.0
# Source it (`. bringup/consumer_env.sh`) in the shell of a program outside the project (nbv_topic,
# a Cyclone DDS program, a ROS 2 node or `ros2 topic echo`) that should see a run's topics: the
# run's Cyclone configuration, domain and discovery tag (docs/pipeline.md, "ROS 2 and other
# programs outside the project"). NBV_DDS_DOMAIN and NBV_DDS_TAG are those of the run.
nbv_root="$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)"
export CYCLONEDDS_URI="file://${nbv_root}/bringup/cyclonedds_loopback.xml"
export NBV_DDS_DOMAIN="${NBV_DDS_DOMAIN:-0}"
export NBV_DDS_TAG="${NBV_DDS_TAG:-}"
export ROS_DOMAIN_ID="${NBV_DDS_DOMAIN}"
export RMW_IMPLEMENTATION=rmw_cyclonedds_cpp
unset nbv_root
