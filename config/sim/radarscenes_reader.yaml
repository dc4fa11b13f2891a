# Defaults of the RadarScenes-layout reader (rdogm::radarscenes::ReaderOptions::fromYaml).
# Real RadarScenes sensors.json only gives each radar's id and mounting (x, y, yaw); the coverage and
# noise below are used for every sensor that does not state its own (files written by dogm_sim do).
coverage_defaults:
  fov_half_deg: 70.0        # RadarScenes azimuth statistics: |azimuth_sc| <= 1.2217 rad
  min_range_m: 0.5          # sequence_1: smallest range 0.84 m
  max_range_m: 100.0        # sequence_1: largest range 99.75 m
  range_std_m: 0.15
  azimuth_std_deg: 1.0
  range_rate_std_mps: 0.1
# Deliver every n-th scan of each sensor (1 = all). Dropped scans are counted as "decimated".
decimate: 1
# Use vr_compensated recomputed from /odometry and the mounting instead of the stored value.
recompute_vr_compensated: false
# A stored vr_compensated further than this from the recomputed one counts as a mismatch.
vr_compensated_tolerance_mps: 0.05
# Read each radar_data.h5 once in a child process first: libhdf5 crashing on a corrupt file
# becomes a one-line error naming the file (docs/reliability.md). One extra read per sequence.
isolate_hdf5: true
