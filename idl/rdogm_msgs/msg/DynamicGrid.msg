# The dynamic occupancy grid after one update. Same fields and packing as DynamicGrid.idl (read
# the comment there for geometry and scale factors).
float32 PROBABILITY_SCALE=255.0
std_msgs/Header header
uint32 sensor_id
float32 resolution
uint32 width
uint32 height
geometry_msgs/Pose origin
geometry_msgs/Pose ego_pose
geometry_msgs/Twist ego_twist
uint8[] p_unknown
uint8[] p_free
uint8[] p_static
uint8[] p_dynamic
uint32[] vel_cells
float32[] mean_vx
float32[] mean_vy
float32[] var_vx
float32[] var_vy
float32[] cov_vxy
uint32 num_particles
