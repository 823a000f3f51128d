# walk/msg/Alarm: the DDS type walk::msg::dds_::Alarm_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
float64 time
uint8 kind  # 0 fall, 1 joint limit, 2 motor fault
string source  # link or joint name
string message
uint8 FALL=0
uint8 JOINT_LIMIT=1
uint8 MOTOR_FAULT=2
