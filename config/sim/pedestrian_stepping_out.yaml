# dogm_sim scenario: a pedestrian steps out between two parked cars 15 m ahead of the standing ego
# vehicle (appears in the 1 m gap at 3 s, then crosses at 1.3 m/s). Until it leaves the gap the
# parked cars shadow it and the cells it enters were static or unknown, not free. Poses in the ego
# start frame (x forward, y left).
scenario: pedestrian_stepping_out
sequence_name: sequence_1
category: validation
duration_s: 10.0
sensors: paper
time_origin_us: 100000000000
odometry_rate_hz: 100.0
world_origin: {x_m: 30.0, y_m: -15.0, yaw_deg: 60.0}
ego:
  initial_speed_mps: 0.0
  segments:
    - {duration_s: 60.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
objects:
  # At 3 s at (14.75, -6.0), between the parked cars; present from then on.
  - {profile: pedestrian, x_m: 14.75, y_m: -9.9, heading_deg: 90.0, speed_mps: 1.3, start_s: 3.0}
static:
  boxes:
    - {profile: parked_car, x_m: 12.0, y_m: -4.0, heading_deg: 0.0}
    - {profile: parked_car, x_m: 17.5, y_m: -4.0, heading_deg: 0.0}
    - {profile: parked_car, x_m: 23.0, y_m: -4.0, heading_deg: 0.0}
    - {profile: parked_car, x_m: 15.0, y_m: 5.0, heading_deg: 0.0}
  poles:
    - {x_m: 8.0, y_m: -6.5}
    - {x_m: 28.0, y_m: -6.5}
  walls:
    - {x0_m: -10.0, y0_m: -11.0, x1_m: 60.0, y1_m: -11.0}
    - {x0_m: -10.0, y0_m: 9.0, x1_m: 60.0, y1_m: 9.0}
