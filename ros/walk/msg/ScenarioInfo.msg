# walk/msg/ScenarioInfo: the DDS type walk::msg::dds_::ScenarioInfo_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
string name
string model
string yaml
uint64 revision  # +1 per load, reset or terrain edit
float64 ground_z  # the ground plane's height [m]
TerrainObject[] terrain  # the current terrain objects
