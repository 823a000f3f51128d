# walk/msg/PlannedFootstep: the DDS type walk::msg::dds_::PlannedFootstep_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
uint8 robot_side  # 0 left, 1 right
Pose sole  # sole frame at the landing, world
float64 lift_off_time  # start of its SSP (server clock) [s]
float64 touch_down_time  # end of its SSP, start of the DSP after it [s]
float64 transfer_end_time  # end of that DSP [s]
