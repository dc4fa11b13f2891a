# dogm_sim scenario: the ego vehicle drives at 8 m/s along a walled street with parked cars on both
# sides; an oncoming car at 10 m/s in the other lane and a pedestrian group crossing ahead. Every
# static structure moves through the grid, so false dynamic cells on parked cars and walls and the
# static map taking the movers' cells are what it tests. Positions in the ego start frame (x along
# the street, y left; ego lane y = 0, oncoming lane y = 3.5).
scenario: drive_by
sequence_name: sequence_1
category: validation
duration_s: 15.0
sensors: paper
time_origin_us: 100000000000
odometry_rate_hz: 100.0
world_origin: {x_m: -60.0, y_m: 200.0, yaw_deg: -30.0}
ego:
  initial_speed_mps: 8.0
  segments:
    - {duration_s: 60.0, accel_mps2: 0.0, yaw_rate_deg_s: 0.0}
street:
  x_start_m: -30.0
  x_end_m: 200.0
  side_streets_x_m: [95.0]
  side_street_width_m: 12.0
  walls: {sides_y_m: [-7.5, 11.0], segment_length_m: [20.0, 40.0], gap_m: [2.0, 6.0],
          thickness_m: 0.3}
  poles: {sides_y_m: [-5.0, 8.5], spacing_m: [15.0, 25.0]}
  parked_cars: {sides_y_m: [-3.3, 6.8], gap_m: [1.0, 6.0], probability: 0.85,
                length_m: [4.1, 4.9]}
objects:
  - {profile: car, x_m: 140.0, y_m: 3.5, heading_deg: 180.0, speed_mps: 10.0}
  # Crosses the street from the right at the side street, about 12 m ahead of the ego at 10 s.
  - {profile: pedestrian_group, x_m: 95.0, y_m: -17.0, heading_deg: 90.0, speed_mps: 1.2}
