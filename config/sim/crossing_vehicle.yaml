# dogm_sim scenario: a car crossing in front of the ego vehicle at 30 km/h (the paper's first test,
# Sec. IV-A). The ego vehicle creeps towards the crossing; a parked car, poles and a facade give
# static detections. Poses of objects are in the ego start frame (x forward, y left).
scenario: crossing_vehicle
sequence_name: sequence_1
category: validation
duration_s: 12.0
sensors: paper
time_origin_us: 100000000000
odometry_rate_hz: 100.0
world_origin: {x_m: 250.0, y_m: -120.0, yaw_deg: 35.0}   # ego start pose in the sequence frame
ego:
  initial_speed_mps: 1.5
  segments:
    - {duration_s: 60.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
objects:
  # 30 km/h = 8.3333 m/s, from the right to the left, 22 m ahead of the ego start.
  - {profile: car, x_m: 22.0, y_m: -55.0, heading_deg: 90.0, speed_mps: 8.333333}
static:
  boxes:
    - {profile: parked_car, x_m: 10.0, y_m: 5.5, heading_deg: 0.0}
    - {profile: parked_car, x_m: 3.0, y_m: -5.0, heading_deg: 0.0}
  poles:
    - {x_m: 15.0, y_m: -6.5}
    - {x_m: 15.0, y_m: 7.0}
    - {x_m: 30.0, y_m: -8.0}
    - {x_m: 30.0, y_m: 9.0}
  walls:
    - {x0_m: 42.0, y0_m: -60.0, x1_m: 42.0, y1_m: -6.0}
    - {x0_m: 42.0, y0_m: 6.0, x1_m: 42.0, y1_m: 60.0}
    - {x0_m: -20.0, y0_m: -12.0, x1_m: 14.0, y1_m: -12.0}
