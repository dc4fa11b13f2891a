# One scan of one radar. Same fields as RadarScan.idl.
std_msgs/Header header          # stamp = scan time, frame_id = radar_<sensor_id>
uint32 sensor_id
float64 mount_x                 # m, vehicle frame
float64 mount_y                 # m
float64 mount_yaw               # rad
float64 fov_half_angle          # rad
float64 min_range               # m
float64 max_range               # m
float64 azimuth_std             # rad
float64 range_std               # m
float64 range_rate_std          # m/s
float64 ego_x                   # m, world frame
float64 ego_y                   # m
float64 ego_yaw                 # rad
float64 ego_vx                  # m/s
float64 ego_yaw_rate            # rad/s
RadarDetection[] detections
