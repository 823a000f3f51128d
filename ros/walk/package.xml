<?xml version="1.0"?>
<?xml-model href="http://download.ros.org/schema/package_format3.xsd" schematypens="http://www.w3.org/2001/XMLSchema"?>
<package format="3">
  <name>walk</name>
  <version>0.19.0</version>
  <description>
    The messages of the humanoid-walk server (walk-server) in ROS 2 form: walk/msg/X is the DDS type
    walk::msg::dds_::X_ of server/idl/walk_msgs.idl, so ros2 topic pub / echo and rclcpp / rclpy nodes
    talk to walk-server directly (topics /ROBOT/request/route, /ROBOT/state, ...; docs/DDS.md, "ROS 2").
  </description>
  <maintainer email="humanoid-walk@example.invalid">humanoid-walk</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>ament_cmake</buildtool_depend>
  <buildtool_depend>rosidl_default_generators</buildtool_depend>
  <exec_depend>rosidl_default_runtime</exec_depend>
  <member_of_group>rosidl_interface_packages</member_of_group>

  <export>
    <build_type>ament_cmake</build_type>
  </export>
</package>
