# walk/msg/Route: the DDS type walk::msg::dds_::Route_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
RequestHeader header
Waypoint[] waypoints
uint8 execution_mode  # 0 override, 1 queue
float64 step_length  # 0: the robot's default
uint8 OVERRIDE=0
uint8 QUEUE=1
