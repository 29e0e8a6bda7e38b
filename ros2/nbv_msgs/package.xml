<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>nbv_msgs</name>
  <version>0.1.0</version>
  <description>
    The messages of the nbv next-best-view pipeline (snippets, candidate sets, oracle labels, VIN
    scores, episode steps, store acknowledgements, component status), so ROS 2 tools and nodes see
    and echo the pipeline's DDS topics. The same types as idl/nbv.idl in the nbv repository.
  </description>
  <maintainer email="nbv@example.org">nbv developers</maintainer>
  <license>Apache-2.0</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
