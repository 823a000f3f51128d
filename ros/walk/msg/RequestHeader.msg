# walk/msg/RequestHeader: the DDS type walk::msg::dds_::RequestHeader_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
string client_id
uint64 seq
