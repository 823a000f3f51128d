# walk/msg/TerrainObject: the DDS type walk::msg::dds_::TerrainObject_ of server/idl/walk_msgs.idl (docs/DDS.md, "ROS 2").
string id
uint8 object_type  # 0 box, 1 slope, 2 overhead
float64[2] center  # footprint centre x, y in world [m]
float64 yaw  # footprint rotation about world z [rad]
float64[2] half_size  # footprint half-extents along its local x, y [m]
float64 bottom_z  # underside height [m]
float64 top_z  # top height at the footprint centre [m]
float64 top_slope  # dz/du of the top along its local x
bool floating  # does not rest on what is under it
