# walk/msg/WalkingStatus: the DDS type walk::msg::dds_::WalkingStatus_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
float64 time
uint64 plan_id
uint8 status  # 0 started, 1 completed, 2 paused, 3 resumed, 4 aborted, 5 fell, 6 replanned, 7 failed
int32 steps_completed
int32 steps_total
float64 replan_latency  # replanned / started: request arrival to new plan ready [s]
string detail
float64 zmp_error_mean  # the walk's mean |measured ZMP - reference| (xy) so far [m]
float64 zmp_error_max  # its largest [m]
int32 zmp_error_samples
uint8 STARTED=0
uint8 COMPLETED=1
uint8 PAUSED=2
uint8 RESUMED=3
uint8 ABORTED=4
uint8 FELL=5
uint8 REPLANNED=6
uint8 FAILED=7
