# walk/msg/FootstepData: the DDS type walk::msg::dds_::FootstepData_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
uint8 robot_side  # 0 left, 1 right
float64[3] location  # sole frame position in world
float64[4] orientation  # sole frame orientation (x, y, z, w)
float64 swing_height  # [m]
float64 swing_duration  # single support of this step [s]
float64 transfer_duration  # double support after the step lands [s]
bool has_cog_height
float64 cog_height  # nominal COG height above the support for this step [m]
