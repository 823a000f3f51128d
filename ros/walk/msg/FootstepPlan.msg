# walk/msg/FootstepPlan: the DDS type walk::msg::dds_::FootstepPlan_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
float64 time  # server clock when the plan took over [s]
uint64 plan_id  # the walk's plan id (status/walking, status/footstep); 0: none
uint64 revision  # +1 per published plan
uint8 kind  # 0 footsteps, 1 route, 2 stop (pause or abort), 3 none (standing after a load or reset)
bool replanned  # continues the walk that was running
float64 start_time  # the plan's first sample [s]
float64 end_time  # its last sample [s]
Pose[2] initial_sole  # left, right sole frames at its start
PlannedFootstep[] footsteps
SupportPhase[] phases
