# walk/msg/FootstepStatus: the DDS type walk::msg::dds_::FootstepStatus_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
float64 time
uint64 plan_id
int32 step_index
uint8 status  # 0 started, 1 completed
uint8 robot_side  # 0 left, 1 right
Pose desired
Pose actual
