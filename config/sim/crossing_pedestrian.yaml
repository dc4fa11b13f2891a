# dogm_sim scenario: a pedestrian crossing in front of the standing ego vehicle (the paper's second
# test, Sec. IV-A). Straight ahead the walking direction is perpendicular to the line of sight, so
# the range rate is about 0 for part of the crossing. Poses in the ego start frame.
scenario: crossing_pedestrian
sequence_name: sequence_1
category: validation
duration_s: 13.0
sensors: paper
time_origin_us: 100000000000
odometry_rate_hz: 100.0
world_origin: {x_m: -80.0, y_m: 40.0, yaw_deg: -120.0}
ego:
  initial_speed_mps: 0.0
  segments:
    - {duration_s: 60.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
objects:
  - {profile: pedestrian, x_m: 12.0, y_m: -8.5, heading_deg: 90.0, speed_mps: 1.35}
static:
  boxes:
    - {profile: parked_car, x_m: 6.0, y_m: -4.5, heading_deg: 0.0}
    - {profile: parked_car, x_m: 20.0, y_m: 4.5, heading_deg: 0.0}
  poles:
    - {x_m: 9.0, y_m: -6.0}
    - {x_m: 16.0, y_m: 6.0}
    - {x_m: 25.0, y_m: -6.0}
  walls:
    - {x0_m: -10.0, y0_m: -10.0, x1_m: 60.0, y1_m: -10.0}
    - {x0_m: -10.0, y0_m: 10.0, x1_m: 60.0, y1_m: 10.0}
