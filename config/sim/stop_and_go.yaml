# dogm_sim scenario: stop-and-go at an intersection. The ego vehicle waits at the stop line; a car
# stands 3 s on the crossing road 18 m ahead, then crosses from right to left at 5 m/s; a
# pedestrian stands 5 s at the kerb 12 m ahead, then crosses at 1.3 m/s. While an object stands it
# is static (no ground-truth row, its points labelled static, as nuScenes' "stopped" / "standing"),
# so cells that were never free must turn dynamic when it starts. Poses in the ego start frame
# (x forward, y left).
scenario: stop_and_go
sequence_name: sequence_1
category: validation
duration_s: 12.0
sensors: paper
time_origin_us: 100000000000
odometry_rate_hz: 100.0
world_origin: {x_m: 40.0, y_m: 90.0, yaw_deg: 160.0}
ego:
  initial_speed_mps: 0.0
  segments:
    - {duration_s: 60.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
objects:
  - {profile: car, x_m: 18.0, y_m: -8.0, heading_deg: 90.0, speed_mps: 5.0, moves_from_s: 3.0}
  - {profile: pedestrian, x_m: 12.0, y_m: 6.0, heading_deg: -90.0, speed_mps: 1.3, moves_from_s: 5.0}
static:
  boxes:
    - {profile: parked_car, x_m: 6.0, y_m: -5.0, heading_deg: 0.0}
    - {profile: parked_car, x_m: 26.0, y_m: 6.0, heading_deg: 0.0}
  poles:
    - {x_m: 10.0, y_m: -6.5}
    - {x_m: 10.0, y_m: 7.5}
    - {x_m: 27.0, y_m: -7.5}
  walls:
    - {x0_m: -15.0, y0_m: -11.0, x1_m: 12.0, y1_m: -11.0}
    - {x0_m: -15.0, y0_m: 11.0, x1_m: 12.0, y1_m: 11.0}
    - {x0_m: 24.0, y0_m: -11.0, x1_m: 50.0, y1_m: -11.0}
    - {x0_m: 24.0, y0_m: 11.0, x1_m: 50.0, y1_m: 11.0}
    - {x0_m: 45.0, y0_m: -60.0, x1_m: 45.0, y1_m: 60.0}
