# dogm_sim scenario: a cyclist at 4 m/s on a diagonal (heading 135° in the ego frame) that crosses
# 20 m ahead of the standing ego vehicle: the line of sight turns from radial to tangential along
# the track. Poses in the ego start frame (x forward, y left).
scenario: cyclist_diagonal
sequence_name: sequence_1
category: validation
duration_s: 12.0
sensors: paper
time_origin_us: 100000000000
odometry_rate_hz: 100.0
world_origin: {x_m: -40.0, y_m: 10.0, yaw_deg: 15.0}
ego:
  initial_speed_mps: 0.0
  segments:
    - {duration_s: 60.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
objects:
  - {profile: bicycle, x_m: 45.0, y_m: -25.0, heading_deg: 135.0, speed_mps: 4.0}
static:
  boxes:
    - {profile: parked_car, x_m: 8.0, y_m: -5.0, heading_deg: 0.0}
    - {profile: parked_car, x_m: 30.0, y_m: 7.0, heading_deg: 0.0}
  poles:
    - {x_m: 12.0, y_m: 6.0}
    - {x_m: 25.0, y_m: -7.0}
  walls:
    - {x0_m: 55.0, y0_m: -40.0, x1_m: 55.0, y1_m: 40.0}
