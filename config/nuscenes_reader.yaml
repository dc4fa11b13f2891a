# The nuScenes-layout reader (rdogm::dataset::NuScenesOptions::fromYaml; docs/nuscenes_io.md).
# Read by dogm_eval, dogm_bridge and dogm_convert for a nuScenes root (--scene NAME).

# Radar channels to read (a subset of RADAR_FRONT, RADAR_FRONT_LEFT, RADAR_FRONT_RIGHT,
# RADAR_BACK_LEFT, RADAR_BACK_RIGHT; sensor ids 1..5 in that order). Absent or empty: all five.
channels: []
# Every scan at the radar's native rate (about 13 Hz) where the scene has sweeps; false: key frames
# only (about 2 Hz).
use_sweeps: true
# The nuScenes devkit's default point filter (nuscenes.utils.data_classes.RadarPointCloud).
point_filter:
  enabled: true
  invalid_states: [0]       # cluster valid
  dyn_prop_min: 0           # moving .. stationary candidate, crossing; 7 (= unknown) dropped
  dyn_prop_max: 6
  ambig_states: [3]         # Doppler unambiguous
# Coverage and noise of every radar: Continental ARS 408-21 data sheet (Continental, "ARS 408-21
# Premium Long Range Radar Sensor 77 GHz", technical data): near scan 0.20..70 m at +-45 deg
# (to +-60 deg at reduced range), far scan to 250 m at +-9 deg; distance accuracy +-0.10 m near,
# +-0.40 m far; azimuth accuracy +-0.3 deg at boresight, +-1 deg at +-45 deg, +-5 deg at +-60 deg;
# velocity resolution 0.43 km/h (0.12 m/s) near, accuracy 0.1 km/h. One mount holds one field of
# view: the near scan's, which covers the grid around the vehicle.
coverage:
  fov_half_deg: 60.0
  min_range_m: 0.2
  max_range_m: 70.0
  range_std_m: 0.10
  azimuth_std_deg: 1.0
  range_rate_std_mps: 0.12
# Compensated range rate recomputed from odometry and mounting instead of the file's
# vx_comp / vy_comp (their agreement is in the reader's summary line).
recompute_compensated: false
# Ego speed and yaw rate from the ego_pose sequence: central difference over this span (s).
velocity_window_s: 0.2
# A radar point up to this far outside a moving box (in length and width) is that object's (m).
box_margin_m: 0.3
# A cycle.with_rider box counts as moving above this speed (from its neighbouring annotations).
cycle_moving_speed_mps: 0.5
# A vehicle.moving / pedestrian.moving box whose centre moves slower than this to its neighbouring
# annotations counts as standing, i.e. static (m/s; 0: the attribute alone). nuScenes annotators
# flip moving / stopped on a vehicle that stands (scene-0916's bus at its stop, 0.04 m/s).
standing_speed_mps: 0.5
# A scan farther than this from the nearest ego pose is skipped and counted (s).
max_pose_gap_s: 0.1
