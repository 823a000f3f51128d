# walk/msg/RobotState: the DDS type walk::msg::dds_::RobotState_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
float64 time
uint64 cycle
uint8 mode  # 0 standing, 1 walking, 2 paused, 3 fallen
uint8 support_phase  # 0 DSP, 1 SSP
uint8 stance_side  # 0 left, 1 right
int32 step_index
int32 steps_total
Pose base  # pelvis in world
float64[] q
float64[] q_dot
float64[] tau
float64[] q_command  # the joint targets sent to the motors this cycle (q order) [rad]
float64[] q_dot_command  # their velocities [rad/s]
float64[3] cog_planned
float64[3] cog_actual
float64[3] zmp_reference
float64[3] zmp_model
float64[3] zmp_measured
bool zmp_measured_valid
Wrench[2] foot_wrench  # left, right: ground on foot, ankle sensor frame
Pose[2] sole  # left, right sole frames in world (measured)
