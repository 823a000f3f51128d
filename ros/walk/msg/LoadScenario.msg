# walk/msg/LoadScenario: the DDS type walk::msg::dds_::LoadScenario_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
RequestHeader header
string name
string yaml
bool reset
