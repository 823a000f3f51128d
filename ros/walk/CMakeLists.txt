# The ROS 2 interface package `walk` (docs/DDS.md, "ROS 2"): build it in a colcon workspace
# (ln -s <repo>/ros/walk ~/ws/src/walk && colcon build --packages-select walk). It is not part of
# the project's own CMake build; tests/ros checks that these messages and server/idl/walk_msgs.idl
# describe the same types field by field.
cmake_minimum_required(VERSION 3.8)
project(walk)

find_package(ament_cmake REQUIRED)
find_package(rosidl_default_generators REQUIRED)

rosidl_generate_interfaces(${PROJECT_NAME}
  msg/RequestHeader.msg msg/Pose.msg msg/Wrench.msg
  msg/LoadScenario.msg msg/Waypoint.msg msg/Route.msg msg/FootstepData.msg msg/FootstepDataList.msg
  msg/TerrainEdit.msg msg/Command.msg
  msg/Reply.msg msg/FootstepStatus.msg msg/WalkingStatus.msg msg/ScenarioInfo.msg
  msg/RobotState.msg msg/Alarm.msg
  msg/TerrainObject.msg msg/PlannedFootstep.msg msg/SupportPhase.msg msg/FootstepPlan.msg)

ament_export_dependencies(rosidl_default_runtime)
ament_package()
