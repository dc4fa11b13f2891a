# dogm_sim scenario: a 12 m bus crossing 25 m ahead of the slowly creeping ego vehicle at 8 m/s: a
# long object whose points spread over its side, and whose ends have a range rate of opposite
# sign relative to its centre's line of sight. Poses in the ego start frame (x forward, y left).
scenario: bus_crossing
sequence_name: sequence_1
category: validation
duration_s: 12.0
sensors: paper
time_origin_us: 100000000000
odometry_rate_hz: 100.0
world_origin: {x_m: 250.0, y_m: -120.0, yaw_deg: 35.0}
ego:
  initial_speed_mps: 1.5
  segments:
    - {duration_s: 60.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
objects:
  - {profile: bus, x_m: 25.0, y_m: -50.0, heading_deg: 90.0, speed_mps: 8.0}
static:
  boxes:
    - {profile: parked_car, x_m: 10.0, y_m: 5.5, heading_deg: 0.0}
    - {profile: parked_car, x_m: 3.0, y_m: -5.0, heading_deg: 0.0}
  poles:
    - {x_m: 15.0, y_m: -6.5}
    - {x_m: 15.0, y_m: 7.0}
  walls:
    - {x0_m: 45.0, y0_m: -60.0, x1_m: 45.0, y1_m: -6.0}
    - {x0_m: 45.0, y0_m: 6.0, x1_m: 45.0, y1_m: 60.0}
