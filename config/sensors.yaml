# dogm_bridge --ros2-input: radar mountings keyed by the frame_id of the ROS 2 radar messages, and
# the timing bounds of the ROS 2 input (rdogm::bridge::Ros2InputConfig; docs/ros2.md).
# Angles: keys *_rad or *_deg. Everything else SI. Frames (REP 103/105): base_link = rear-axle
# centre, x forward, y left; radar_<id> = x along the boresight, azimuth counter-clockwise.

# The drivers' range rate: raw (the bridge ego-compensates it with the odometry) or compensated
# (already ego-motion compensated by the driver). A sensor may override it with its own key.
range_rate: raw

# A scan older than the newest odometry sample by more than this is dropped (counter too_old).
max_scan_age_s: 0.5
# A scan newer than every odometry sample waits this long (wall clock) for odometry to cover it;
# then its ego state is extrapolated from the newest sample by at most max_extrapolation_s, else
# it is dropped (counter no_odometry).
odometry_wait_s: 0.3
max_extrapolation_s: 0.05
# Odometry kept for interpolation.
odometry_history_s: 5.0
# Scans waiting for odometry; beyond this the oldest is dropped (counter overflow).
max_pending_scans: 50

# Clouds whose frame_id is base_link are already in the vehicle frame: range and azimuth are taken
# relative to this mounting (a virtual all-round sensor at the rear-axle centre by default).
base_link: {id: 0, x_m: 0.0, y_m: 0.0, yaw_rad: 0.0, fov_half_deg: 180.0, min_range_m: 0.0,
            max_range_m: 100.0, range_std_m: 0.15, azimuth_std_deg: 1.0, range_rate_std_mps: 0.10}

# The four RadarScenes mountings (sensors.json), ±70°, 100 m.
sensors:
  radar_1: {id: 1, x_m: 3.663, y_m: -0.873, yaw_rad: -1.48418552, fov_half_deg: 70.0,
            min_range_m: 0.5, max_range_m: 100.0, range_std_m: 0.15, azimuth_std_deg: 1.0,
            range_rate_std_mps: 0.10}
  radar_2: {id: 2, x_m: 3.86, y_m: -0.70, yaw_rad: -0.436185662, fov_half_deg: 70.0,
            min_range_m: 0.5, max_range_m: 100.0, range_std_m: 0.15, azimuth_std_deg: 1.0,
            range_rate_std_mps: 0.10}
  radar_3: {id: 3, x_m: 3.86, y_m: 0.70, yaw_rad: 0.436, fov_half_deg: 70.0,
            min_range_m: 0.5, max_range_m: 100.0, range_std_m: 0.15, azimuth_std_deg: 1.0,
            range_rate_std_mps: 0.10}
  radar_4: {id: 4, x_m: 3.663, y_m: 0.873, yaw_rad: 1.484, fov_half_deg: 70.0,
            min_range_m: 0.5, max_range_m: 100.0, range_std_m: 0.15, azimuth_std_deg: 1.0,
            range_rate_std_mps: 0.10}
