# walk/msg/Pose: the DDS type walk::msg::dds_::Pose_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
float64[3] position
float64[4] orientation  # x, y, z, w
