# walk/msg/Wrench: the DDS type walk::msg::dds_::Wrench_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
float64[3] force
float64[3] torque
