# walk/msg/SupportPhase: the DDS type walk::msg::dds_::SupportPhase_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
uint8 phase  # 0 DSP, 1 SSP
uint8 stance_side  # 0 left, 1 right (in a DSP: the foot the weight moves to)
int32 step_index  # the footstep it belongs to; -1 the initial DSP
float64 start_time  # [s]
float64 end_time  # [s]
