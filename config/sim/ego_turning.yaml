# dogm_sim scenario: the ego vehicle turns left at an intersection at about 20°/s (5 m/s) while a
# car crosses on the other road and a pedestrian walks along the corner: the static world rotates
# through the grid, so ego-motion compensation and false dynamic cells at corners are what it
# tests. Poses in the ego start frame (x forward, y left).
scenario: ego_turning
sequence_name: sequence_1
category: validation
duration_s: 12.0
sensors: paper
time_origin_us: 100000000000
odometry_rate_hz: 100.0
world_origin: {x_m: 500.0, y_m: 500.0, yaw_deg: 0.0}
ego:
  initial_speed_mps: 5.0
  segments:
    - {duration_s: 3.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
    - {duration_s: 4.5, accel_mps2: 0.0, yaw_rate_deg_s: 20.0}
    - {duration_s: 60.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
objects:
  # On the crossing road (x = 30), from the left to the right.
  - {profile: car, x_m: 30.0, y_m: 60.0, heading_deg: -90.0, speed_mps: 9.0}
  - {profile: pedestrian, x_m: 9.0, y_m: -9.0, heading_deg: 0.0, speed_mps: 1.3}
static:
  boxes:
    - {profile: parked_car, x_m: 5.0, y_m: -5.0, heading_deg: 0.0}
    - {profile: parked_car, x_m: 22.0, y_m: 30.0, heading_deg: 90.0}
  poles:
    - {x_m: 12.0, y_m: -7.0}
    - {x_m: 20.0, y_m: 8.0}
  walls:
    # Corner buildings of the intersection (roads along x and along x = 18..30).
    - {x0_m: -20.0, y0_m: -8.0, x1_m: 14.0, y1_m: -8.0}
    - {x0_m: 14.0, y0_m: -8.0, x1_m: 14.0, y1_m: -60.0}
    - {x0_m: -20.0, y0_m: 8.0, x1_m: 14.0, y1_m: 8.0}
    - {x0_m: 14.0, y0_m: 8.0, x1_m: 14.0, y1_m: 60.0}
    - {x0_m: 36.0, y0_m: -60.0, x1_m: 36.0, y1_m: 60.0}
