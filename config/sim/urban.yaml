# dogm_sim scenario: the ego vehicle drives through a street with facades, poles and parked cars;
# cars, large vehicles, two-wheelers, pedestrians and pedestrian groups move in varied directions,
# some slow, some perpendicular. Positions in the ego start frame (x along the street, y left);
# the ego lane is y = 0, the oncoming lane y = 3.5. Ranges [a, b] are drawn uniformly per object.
scenario: urban
sequence_name: sequence_1
category: validation
duration_s: 30.0
sensors: paper
time_origin_us: 100000000000
odometry_rate_hz: 100.0
world_origin: {x_m: 120.0, y_m: 60.0, yaw_deg: 80.0}
ego:
  initial_speed_mps: 7.0
  segments:
    - {duration_s: 8.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
    - {duration_s: 2.0, accel_mps2: 0.0, yaw_rate_deg_s: 3.0}
    - {duration_s: 2.0, accel_mps2: 0.0, yaw_rate_deg_s: -3.0}
    - {duration_s: 4.0, accel_mps2: -1.0, yaw_rate_deg_s: 0.0}
    - {duration_s: 6.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
    - {duration_s: 4.0, accel_mps2: 1.0, yaw_rate_deg_s: 0.0}
    - {duration_s: 60.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
street:
  x_start_m: -40.0
  x_end_m: 330.0
  side_streets_x_m: [62.0, 150.0, 245.0]   # gaps in walls, poles and parking
  side_street_width_m: 14.0
  walls: {sides_y_m: [-8.0, 11.5], segment_length_m: [15.0, 40.0], gap_m: [2.0, 8.0],
          thickness_m: 0.3}
  poles: {sides_y_m: [-5.2, 8.7], spacing_m: [12.0, 25.0]}
  parked_cars: {sides_y_m: [-3.3, 6.8], gap_m: [1.0, 9.0], probability: 0.7,
                length_m: [4.1, 4.9]}
traffic:
  - {profile: car, count: 6, x_m: [30.0, 300.0], y_m: [3.3, 3.7], heading_deg: [178.0, 182.0],
     speed_mps: [7.0, 12.0]}
  - {profile: car, count: 3, x_m: [25.0, 120.0], y_m: [-0.2, 0.2], heading_deg: [-1.0, 1.0],
     speed_mps: [9.0, 12.0]}
  - {profile: large_vehicle, count: 1, x_m: [100.0, 250.0], y_m: [3.4, 3.6],
     heading_deg: [179.0, 181.0], speed_mps: [6.0, 9.0]}
  - {profile: truck, count: 1, x_m: [150.0, 300.0], y_m: [3.4, 3.6], heading_deg: [179.0, 181.0],
     speed_mps: [6.0, 9.0]}
  - {profile: bus, count: 1, x_m: [40.0, 120.0], y_m: [-0.1, 0.1], heading_deg: [-0.5, 0.5],
     speed_mps: [9.5, 10.5]}
  - {profile: bicycle, count: 3, x_m: [15.0, 150.0], y_m: [-1.8, -1.5], heading_deg: [-2.0, 2.0],
     speed_mps: [3.0, 6.0]}
  - {profile: motorbike, count: 2, x_m: [60.0, 300.0], y_m: [3.0, 3.8],
     heading_deg: [178.0, 182.0], speed_mps: [8.0, 13.0]}
  - {profile: pedestrian, count: 6, x_m: [0.0, 240.0], y_m: [-6.8, -6.2],
     heading_deg: [-10.0, 10.0], speed_mps: [0.5, 1.6]}
  - {profile: pedestrian, count: 6, x_m: [0.0, 240.0], y_m: [9.7, 10.3],
     heading_deg: [170.0, 190.0], speed_mps: [0.5, 1.6]}
  - {profile: pedestrian_group, count: 2, x_m: [20.0, 200.0], y_m: [-6.8, -6.2],
     heading_deg: [175.0, 185.0], speed_mps: [0.6, 1.2]}
  - {profile: pedestrian_group, count: 1, x_m: [20.0, 200.0], y_m: [9.7, 10.3],
     heading_deg: [-5.0, 5.0], speed_mps: [0.6, 1.2]}
objects:
  # Perpendicular movers at the side streets, timed to cross ahead of the ego vehicle.
  - {profile: pedestrian, x_m: 62.0, y_m: -7.0, heading_deg: 90.0, speed_mps: 1.3}
  - {profile: pedestrian, x_m: 64.0, y_m: 12.0, heading_deg: -90.0, speed_mps: 0.8}
  - {profile: pedestrian_group, x_m: 150.0, y_m: 11.0, heading_deg: -90.0, speed_mps: 0.9,
     start_s: 0.0}
  - {profile: car, x_m: 150.0, y_m: -150.0, heading_deg: 90.0, speed_mps: 8.0}
  - {profile: car, x_m: 245.0, y_m: 180.0, heading_deg: -90.0, speed_mps: 7.0}
  - {profile: bicycle, x_m: 148.0, y_m: 60.0, heading_deg: -90.0, speed_mps: 4.0}
