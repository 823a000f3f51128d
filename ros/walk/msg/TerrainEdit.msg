# walk/msg/TerrainEdit: the DDS type walk::msg::dds_::TerrainEdit_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
RequestHeader header
uint8 action  # 0 add, 1 move, 2 remove
string object_id
uint8 object_type  # add: 0 box, 1 slope, 2 overhead
float64[3] center  # add: box centre; slope: footprint centre x, y (z unused)
float64[3] size  # add: box size; slope: length, width (z unused)
float64 yaw  # add [rad]
float64 height_start  # add, slope: height at its -x end [m]
float64 height_end  # add, slope: height at its +x end [m]
float64[3] delta  # move: translation [m]
float64 delta_yaw  # move: rotation about z [rad]
