# walk/msg/Waypoint: the DDS type walk::msg::dds_::Waypoint_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
float64 x
float64 y
float64 yaw
