# dogm_sim scenario: a slow pedestrian (0.8 m/s) crossing 16 m ahead of the standing ego vehicle,
# off the sensors' axis so that the radial part of its motion stays below 0.35 m/s for every radar
# of the paper's set all along (0.25-0.34 m/s): the range rate cannot tell it from static
# structure, only Radar-Dynablox (free space that becomes occupied) can. Poses in the ego start
# frame (x forward, y left).
scenario: slow_pedestrian
sequence_name: sequence_1
category: validation
duration_s: 12.0
sensors: paper
time_origin_us: 100000000000
odometry_rate_hz: 100.0
world_origin: {x_m: -80.0, y_m: 40.0, yaw_deg: -120.0}
ego:
  initial_speed_mps: 0.0
  segments:
    - {duration_s: 60.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
objects:
  - {profile: pedestrian, x_m: 16.0, y_m: -4.8, heading_deg: 90.0, speed_mps: 0.8}
static:
  boxes:
    - {profile: parked_car, x_m: 6.0, y_m: -4.5, heading_deg: 0.0}
    - {profile: parked_car, x_m: 24.0, y_m: 4.5, heading_deg: 0.0}
  poles:
    - {x_m: 9.0, y_m: -6.0}
    - {x_m: 25.0, y_m: -6.0}
  walls:
    - {x0_m: -10.0, y0_m: -10.0, x1_m: 60.0, y1_m: -10.0}
    - {x0_m: -10.0, y0_m: 10.0, x1_m: 60.0, y1_m: 10.0}
