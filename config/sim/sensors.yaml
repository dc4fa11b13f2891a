# dogm_sim: sensor sets, radar measurement model and object profiles (rdogm::sim::SensorsConfig).
# Angles in degrees in this file (keys *_deg), everything else SI.

sensor_sets:
  # The paper's test vehicle (Sec. IV-A): a smartmicro UMRR-11 long-range radar in the front and four
  # UMRR-96 corner radars. Coverage, rates and noise are our assumptions from the public data sheets
  # (stated in docs/simulator.md), not measured values.
  paper:
    - {id: 1, name: front_umrr11, x_m: 3.90, y_m: 0.00, yaw_deg: 0.0, fov_half_deg: 50.0,
       min_range_m: 0.5, max_range_m: 160.0, rate_hz: 18.0, phase_s: 0.000,
       range_std_m: 0.25, azimuth_std_deg: 0.6, range_rate_std_mps: 0.10}
    - {id: 2, name: front_left_umrr96, x_m: 3.60, y_m: 0.80, yaw_deg: 45.0, fov_half_deg: 75.0,
       min_range_m: 0.3, max_range_m: 70.0, rate_hz: 20.0, phase_s: 0.011,
       range_std_m: 0.15, azimuth_std_deg: 1.0, range_rate_std_mps: 0.10}
    - {id: 3, name: front_right_umrr96, x_m: 3.60, y_m: -0.80, yaw_deg: -45.0, fov_half_deg: 75.0,
       min_range_m: 0.3, max_range_m: 70.0, rate_hz: 20.0, phase_s: 0.023,
       range_std_m: 0.15, azimuth_std_deg: 1.0, range_rate_std_mps: 0.10}
    - {id: 4, name: rear_left_umrr96, x_m: -0.90, y_m: 0.80, yaw_deg: 135.0, fov_half_deg: 75.0,
       min_range_m: 0.3, max_range_m: 70.0, rate_hz: 20.0, phase_s: 0.035,
       range_std_m: 0.15, azimuth_std_deg: 1.0, range_rate_std_mps: 0.10}
    - {id: 5, name: rear_right_umrr96, x_m: -0.90, y_m: -0.80, yaw_deg: -135.0, fov_half_deg: 75.0,
       min_range_m: 0.3, max_range_m: 70.0, rate_hz: 20.0, phase_s: 0.047,
       range_std_m: 0.15, azimuth_std_deg: 1.0, range_rate_std_mps: 0.10}
  # The four RadarScenes mountings (format notes, sensors.json), ±70° (RadarScenes azimuth
  # statistics), 100 m, each at about 13.5 Hz, staggered by a quarter period.
  radarscenes:
    - {id: 1, name: radar_1, x_m: 3.663, y_m: -0.873, yaw_rad: -1.48418552, fov_half_deg: 70.0,
       min_range_m: 0.5, max_range_m: 100.0, rate_hz: 13.5, phase_s: 0.000,
       range_std_m: 0.15, azimuth_std_deg: 1.0, range_rate_std_mps: 0.10}
    - {id: 2, name: radar_2, x_m: 3.86, y_m: -0.70, yaw_rad: -0.436185662, fov_half_deg: 70.0,
       min_range_m: 0.5, max_range_m: 100.0, rate_hz: 13.5, phase_s: 0.0185,
       range_std_m: 0.15, azimuth_std_deg: 1.0, range_rate_std_mps: 0.10}
    - {id: 3, name: radar_3, x_m: 3.86, y_m: 0.70, yaw_rad: 0.436, fov_half_deg: 70.0,
       min_range_m: 0.5, max_range_m: 100.0, rate_hz: 13.5, phase_s: 0.0370,
       range_std_m: 0.15, azimuth_std_deg: 1.0, range_rate_std_mps: 0.10}
    - {id: 4, name: radar_4, x_m: 3.663, y_m: 0.873, yaw_rad: 1.484, fov_half_deg: 70.0,
       min_range_m: 0.5, max_range_m: 100.0, rate_hz: 13.5, phase_s: 0.0555,
       range_std_m: 0.15, azimuth_std_deg: 1.0, range_rate_std_mps: 0.10}
  # An ARS 408-like set: the five Continental ARS 408-21 of the nuScenes car at its mountings
  # (calibrated_sensor of scene-0916), each with the near scan of the data sheet (±60°, 70 m,
  # distance σ 0.10 m, azimuth σ 1°, velocity σ 0.12 m/s; config/nuscenes_reader.yaml has the
  # source) at 13 Hz (the sweeps' rate), staggered.
  ars408:
    - {id: 1, name: radar_front, x_m: 3.412, y_m: 0.000, yaw_deg: 0.20, fov_half_deg: 60.0,
       min_range_m: 0.2, max_range_m: 70.0, rate_hz: 13.0, phase_s: 0.000,
       range_std_m: 0.10, azimuth_std_deg: 1.0, range_rate_std_mps: 0.12}
    - {id: 2, name: radar_front_left, x_m: 2.422, y_m: 0.800, yaw_deg: 88.36, fov_half_deg: 60.0,
       min_range_m: 0.2, max_range_m: 70.0, rate_hz: 13.0, phase_s: 0.015,
       range_std_m: 0.10, azimuth_std_deg: 1.0, range_rate_std_mps: 0.12}
    - {id: 3, name: radar_front_right, x_m: 2.422, y_m: -0.800, yaw_deg: -90.98, fov_half_deg: 60.0,
       min_range_m: 0.2, max_range_m: 70.0, rate_hz: 13.0, phase_s: 0.031,
       range_std_m: 0.10, azimuth_std_deg: 1.0, range_rate_std_mps: 0.12}
    - {id: 4, name: radar_back_left, x_m: -0.562, y_m: 0.628, yaw_deg: 174.41, fov_half_deg: 60.0,
       min_range_m: 0.2, max_range_m: 70.0, rate_hz: 13.0, phase_s: 0.046,
       range_std_m: 0.10, azimuth_std_deg: 1.0, range_rate_std_mps: 0.12}
    - {id: 5, name: radar_back_right, x_m: -0.562, y_m: -0.618, yaw_deg: -176.11, fov_half_deg: 60.0,
       min_range_m: 0.2, max_range_m: 70.0, rate_hz: 13.0, phase_s: 0.062,
       range_std_m: 0.10, azimuth_std_deg: 1.0, range_rate_std_mps: 0.12}

  # The same five ARS 408-21 at nuScenes' key-frame rate (2 Hz, the rate of a nuScenes scene
  # without sweeps): each key frame's five scans within 50 ms (scene-0916's median spread 53 ms).
  ars408_keyframes:
    - {id: 1, name: radar_front, x_m: 3.412, y_m: 0.000, yaw_deg: 0.20, fov_half_deg: 60.0,
       min_range_m: 0.2, max_range_m: 70.0, rate_hz: 2.0, phase_s: 0.000,
       range_std_m: 0.10, azimuth_std_deg: 1.0, range_rate_std_mps: 0.12}
    - {id: 2, name: radar_front_left, x_m: 2.422, y_m: 0.800, yaw_deg: 88.36, fov_half_deg: 60.0,
       min_range_m: 0.2, max_range_m: 70.0, rate_hz: 2.0, phase_s: 0.028,
       range_std_m: 0.10, azimuth_std_deg: 1.0, range_rate_std_mps: 0.12}
    - {id: 3, name: radar_front_right, x_m: 2.422, y_m: -0.800, yaw_deg: -90.98, fov_half_deg: 60.0,
       min_range_m: 0.2, max_range_m: 70.0, rate_hz: 2.0, phase_s: 0.045,
       range_std_m: 0.10, azimuth_std_deg: 1.0, range_rate_std_mps: 0.12}
    - {id: 4, name: radar_back_left, x_m: -0.562, y_m: 0.628, yaw_deg: 174.41, fov_half_deg: 60.0,
       min_range_m: 0.2, max_range_m: 70.0, rate_hz: 2.0, phase_s: 0.027,
       range_std_m: 0.10, azimuth_std_deg: 1.0, range_rate_std_mps: 0.12}
    - {id: 5, name: radar_back_right, x_m: -0.562, y_m: -0.618, yaw_deg: -176.11, fov_half_deg: 60.0,
       min_range_m: 0.2, max_range_m: 70.0, rate_hz: 2.0, phase_s: 0.019,
       range_std_m: 0.10, azimuth_std_deg: 1.0, range_rate_std_mps: 0.12}

radar_model:
  # A target of this RCS is detected up to the sensor's max_range_m; others up to
  # max_range_m · 10^((rcs − reference)/40) (radar equation, R ∝ σ^(1/4)).
  reference_rcs_dbsm: 10.0
  # Azimuth noise grows as 1/cos(azimuth) towards the FOV edge, at most by this factor.
  azimuth_std_max_factor: 2.5
  # A point is shadowed when another object crosses its ray this much before it.
  occlusion_margin_m: 0.2
  # Scan timing: Gaussian jitter of each scan time, probability that a scan is missing.
  timestamp_jitter_s: 0.0005
  scan_miss_probability: 0.01
  clutter:
    mean_per_scan: 2.0          # Poisson mean of clutter points per scan
    max_range_fraction: 0.6     # uniform in range up to this fraction of max_range_m
    rcs_mean_dbsm: -18.0
    rcs_std_dbsm: 4.0
    ghost_fraction: 0.3         # share of clutter with a Doppler of its own (multipath ghosts)
    ghost_speed_std_mps: 4.0    # per-axis world velocity of a ghost
    ghost_label_id: 10          # "other": never counted by the evaluation; the rest is 11 static

# Object profiles. Points per scan and object ~ Poisson(min(points_max, points_min +
# points_per_rad · angular width) · visible fraction); each point is kept with p_detect, scaled at
# grazing incidence by (incidence_floor + (1 − incidence_floor)·|cos incidence|).
# velocity_spread_mps: per-point speed spread along the heading (wheels, limbs: micro-Doppler).
profiles:
  car:              {label_id: 0, length_m: 4.5, width_m: 1.8, points_min: 1.0, points_per_rad: 40.0,
                     points_max: 12.0, p_detect: 0.85, rcs_mean_dbsm: 8.0, rcs_std_dbsm: 5.0,
                     velocity_spread_mps: 0.15, incidence_floor: 0.6}
  large_vehicle:    {label_id: 1, length_m: 6.5, width_m: 2.2, points_min: 1.5, points_per_rad: 45.0,
                     points_max: 16.0, p_detect: 0.85, rcs_mean_dbsm: 12.0, rcs_std_dbsm: 5.0,
                     velocity_spread_mps: 0.15, incidence_floor: 0.6}
  truck:            {label_id: 2, length_m: 10.0, width_m: 2.5, points_min: 2.0, points_per_rad: 50.0,
                     points_max: 20.0, p_detect: 0.85, rcs_mean_dbsm: 15.0, rcs_std_dbsm: 6.0,
                     velocity_spread_mps: 0.15, incidence_floor: 0.6}
  bus:              {label_id: 3, length_m: 12.0, width_m: 2.55, points_min: 2.0, points_per_rad: 50.0,
                     points_max: 22.0, p_detect: 0.85, rcs_mean_dbsm: 15.0, rcs_std_dbsm: 6.0,
                     velocity_spread_mps: 0.15, incidence_floor: 0.6}
  bicycle:          {label_id: 5, length_m: 1.8, width_m: 0.6, points_min: 1.0, points_per_rad: 25.0,
                     points_max: 4.0, p_detect: 0.75, rcs_mean_dbsm: 0.0, rcs_std_dbsm: 4.0,
                     velocity_spread_mps: 0.3, incidence_floor: 1.0}
  motorbike:        {label_id: 6, length_m: 2.2, width_m: 0.8, points_min: 1.0, points_per_rad: 25.0,
                     points_max: 5.0, p_detect: 0.8, rcs_mean_dbsm: 3.0, rcs_std_dbsm: 4.0,
                     velocity_spread_mps: 0.3, incidence_floor: 1.0}
  pedestrian:       {label_id: 7, length_m: 0.5, width_m: 0.5, points_min: 1.0, points_per_rad: 15.0,
                     points_max: 3.0, p_detect: 0.7, rcs_mean_dbsm: -6.0, rcs_std_dbsm: 4.0,
                     velocity_spread_mps: 0.45, incidence_floor: 1.0}
  pedestrian_group: {label_id: 8, length_m: 1.2, width_m: 2.0, points_min: 2.0, points_per_rad: 25.0,
                     points_max: 6.0, p_detect: 0.75, rcs_mean_dbsm: -3.0, rcs_std_dbsm: 4.0,
                     velocity_spread_mps: 0.45, incidence_floor: 1.0}
  parked_car:       {label_id: 11, length_m: 4.5, width_m: 1.8, points_min: 1.0, points_per_rad: 40.0,
                     points_max: 12.0, p_detect: 0.85, rcs_mean_dbsm: 8.0, rcs_std_dbsm: 5.0,
                     velocity_spread_mps: 0.0, incidence_floor: 0.6}
  pole:             {label_id: 11, length_m: 0.2, width_m: 0.2, points_min: 1.0, points_per_rad: 0.0,
                     points_max: 2.0, p_detect: 0.8, rcs_mean_dbsm: 5.0, rcs_std_dbsm: 3.0,
                     velocity_spread_mps: 0.0, incidence_floor: 1.0}
  wall:             {label_id: 11, length_m: 20.0, width_m: 0.3, points_min: 0.0, points_per_rad: 30.0,
                     points_max: 60.0, p_detect: 0.6, rcs_mean_dbsm: -4.0, rcs_std_dbsm: 6.0,
                     velocity_spread_mps: 0.0, incidence_floor: 0.15}

# The scattering model (dogm_sim --radar-model scattering). docs/simulator.md ("Scattering model")
# gives the source of every value or says that it is an assumption. It uses each profile's box,
# label, point-count law (points_min, points_per_rad, points_max) and velocity_spread_mps; the
# profiles' p_detect, rcs_* and incidence_floor belong to the outline model only.
scattering_model:
  # Swerling I square-law detection of each scattering centre: P_d = P_fa^(1/(1+SNR)), SNR ∝
  # RCS / R⁴, scaled so that a centre of reference_rcs_dbsm at the sensor's max_range_m is
  # detected with reference_detection_probability. Nothing is reported beyond max_range_m.
  false_alarm_probability: 1.0e-6
  reference_rcs_dbsm: 10.0
  reference_detection_probability: 0.5
  # Azimuth noise grows as 1/cos(azimuth) towards the FOV edge, at most by this factor.
  azimuth_std_max_factor: 2.5
  # Points at a wheel house move along the heading at a uniform factor in [min, max] of the
  # vehicle's speed (a rolling wheel: 0 at the road contact, 2 at the top).
  wheel_speed_min_factor: 0.0
  wheel_speed_max_factor: 2.0
  clutter:
    clumps_per_scan: 0.7        # Poisson mean of clump centres per scan
    points_per_clump_mean: 3.0  # 1 + Poisson(mean − 1) static points per clump
    clump_std_m: 0.4            # Gaussian spread of a clump's points, per axis
    max_range_fraction: 0.6     # clump centres uniform in range up to this fraction of max_range_m
    rcs_mean_dbsm: -18.0
    rcs_std_dbsm: 4.0
  multipath:
    reflector_profiles: [wall]  # faces that mirror moving objects
    probability_per_scan: 0.3   # per (moving object, reflector) pair with a free mirror path
    reflection_loss_db: 6.0     # per bounce; a ghost has two
    label_id: 10                # "other": never counted by the evaluation
  # Per profile: RCS of one scattering centre seen from the front, rear, side (Gaussian lobes of
  # lobe_width_deg σ) and in between (oblique); the share of centres inside the footprint, of
  # those the share at the wheel houses (on the sensor's side, at ±wheelbase_fraction · length/2
  # and track_fraction · width/2, spread wheel_std_m), the rest uniform under the body.
  classes:
    car:              {rcs_front_dbsm: 12.0, rcs_rear_dbsm: 12.0, rcs_side_dbsm: 16.0,
                       rcs_oblique_dbsm: 4.0, lobe_width_deg: 12.0, inside_fraction: 0.3,
                       wheel_fraction: 0.6, wheelbase_fraction: 0.6, track_fraction: 0.85,
                       wheel_std_m: 0.15}
    large_vehicle:    {rcs_front_dbsm: 15.0, rcs_rear_dbsm: 16.0, rcs_side_dbsm: 20.0,
                       rcs_oblique_dbsm: 8.0, lobe_width_deg: 10.0, inside_fraction: 0.3,
                       wheel_fraction: 0.6, wheelbase_fraction: 0.55, track_fraction: 0.85,
                       wheel_std_m: 0.2}
    truck:            {rcs_front_dbsm: 18.0, rcs_rear_dbsm: 20.0, rcs_side_dbsm: 24.0,
                       rcs_oblique_dbsm: 11.0, lobe_width_deg: 8.0, inside_fraction: 0.3,
                       wheel_fraction: 0.6, wheelbase_fraction: 0.6, track_fraction: 0.85,
                       wheel_std_m: 0.25}
    bus:              {rcs_front_dbsm: 18.0, rcs_rear_dbsm: 20.0, rcs_side_dbsm: 24.0,
                       rcs_oblique_dbsm: 11.0, lobe_width_deg: 8.0, inside_fraction: 0.3,
                       wheel_fraction: 0.6, wheelbase_fraction: 0.5, track_fraction: 0.85,
                       wheel_std_m: 0.25}
    bicycle:          {rcs_front_dbsm: 0.0, rcs_rear_dbsm: 0.0, rcs_side_dbsm: 3.0,
                       rcs_oblique_dbsm: 0.0, lobe_width_deg: 15.0, inside_fraction: 0.3,
                       wheel_fraction: 0.5, wheelbase_fraction: 0.6, track_fraction: 0.0,
                       wheel_std_m: 0.1}
    motorbike:        {rcs_front_dbsm: 4.0, rcs_rear_dbsm: 4.0, rcs_side_dbsm: 7.0,
                       rcs_oblique_dbsm: 2.0, lobe_width_deg: 15.0, inside_fraction: 0.3,
                       wheel_fraction: 0.5, wheelbase_fraction: 0.65, track_fraction: 0.0,
                       wheel_std_m: 0.1}
    pedestrian:       {rcs_front_dbsm: -6.0, rcs_rear_dbsm: -6.0, rcs_side_dbsm: -6.0,
                       rcs_oblique_dbsm: -6.0, lobe_width_deg: 10.0, inside_fraction: 0.3,
                       wheel_fraction: 0.0, wheelbase_fraction: 0.0, track_fraction: 0.0,
                       wheel_std_m: 0.0}
    pedestrian_group: {rcs_front_dbsm: -3.0, rcs_rear_dbsm: -3.0, rcs_side_dbsm: -3.0,
                       rcs_oblique_dbsm: -3.0, lobe_width_deg: 10.0, inside_fraction: 0.3,
                       wheel_fraction: 0.0, wheelbase_fraction: 0.0, track_fraction: 0.0,
                       wheel_std_m: 0.0}
    parked_car:       {rcs_front_dbsm: 12.0, rcs_rear_dbsm: 12.0, rcs_side_dbsm: 16.0,
                       rcs_oblique_dbsm: 4.0, lobe_width_deg: 12.0, inside_fraction: 0.3,
                       wheel_fraction: 0.6, wheelbase_fraction: 0.6, track_fraction: 0.85,
                       wheel_std_m: 0.15}
    pole:             {rcs_front_dbsm: 5.0, rcs_rear_dbsm: 5.0, rcs_side_dbsm: 5.0,
                       rcs_oblique_dbsm: 5.0, lobe_width_deg: 10.0, inside_fraction: 0.0,
                       wheel_fraction: 0.0, wheelbase_fraction: 0.0, track_fraction: 0.0,
                       wheel_std_m: 0.0}
    wall:             {rcs_front_dbsm: -6.0, rcs_rear_dbsm: -6.0, rcs_side_dbsm: 8.0,
                       rcs_oblique_dbsm: -6.0, lobe_width_deg: 8.0, inside_fraction: 0.0,
                       wheel_fraction: 0.0, wheelbase_fraction: 0.0, track_fraction: 0.0,
                       wheel_std_m: 0.0}
