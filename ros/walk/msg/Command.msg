# walk/msg/Command: the DDS type walk::msg::dds_::Command_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
RequestHeader header
uint8 command  # 0 pause, 1 resume, 2 abort, 3 take control, 4 release control, 5 ping, 6 run the loaded scenario's walk
uint8 PAUSE=0
uint8 RESUME=1
uint8 ABORT=2
uint8 TAKE_CONTROL=3
uint8 RELEASE_CONTROL=4
uint8 PING=5
uint8 RUN=6
