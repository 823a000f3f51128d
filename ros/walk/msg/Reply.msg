# walk/msg/Reply: the DDS type walk::msg::dds_::Reply_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
string client_id
uint64 seq
uint8 request_kind  # 0 scenario, 1 route, 2 footsteps, 3 terrain, 4 command
bool accepted
string reason  # rejected: names the field and the value
float64 server_time  # server clock at the reply [s]
string control_holder  # with DDS Security: the identity (certificate subject) holding control, "" when free; without: ""
