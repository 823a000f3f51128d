# walk/msg/FootstepDataList: the DDS type walk::msg::dds_::FootstepDataList_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
RequestHeader header
FootstepData[] footstep_data_list
uint8 execution_mode  # 0 override, 1 queue
float64 default_swing_duration  # 0: the robot's default
float64 default_transfer_duration  # 0: the robot's default
float64 final_transfer_duration  # 0: the robot's default
