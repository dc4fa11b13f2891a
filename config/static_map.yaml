# Static map exporter (components/static_map_exporter, docs/static_map.md). SI units: m, s.
# Read by rdogm::static_map::StaticMapParams::fromYamlFile; unknown keys and bad values are refused.

map:
  resolution_m: 0.2     # voxel side; --resolution overrides; a loaded FILE.bt keeps its own
  z_min_m: 0.0          # height band: a static 2-D cell becomes the voxels with centres in [z_min, z_max)
  z_max_m: 2.0

classify:               # which grid cells are evidence (both > 0.5, so classes never overlap)
  static_min_prob: 0.7  # P_static >= this: an occupied hit on the cell's column
  free_min_prob: 0.8    # P_free >= this: a miss on the column (only if it is already in the map)

sensor_model:           # OctoMap log-odds per observation of a column (defaults of octomap::OcTree)
  prob_hit: 0.7
  prob_miss: 0.4
  clamping_min: 0.1192  # log-odds clamped to [logit(0.1192), logit(0.971)] = [-2.0, 3.5]
  clamping_max: 0.971
  occupancy_thres: 0.5  # occupied when P >= this (viewers of the .bt file use 0.5)

update:
  min_cell_interval_s: 0.1     # a world column is integrated at most once per 0.1 s of grid time
  min_static_observations: 3   # consecutive static observations before a new column enters the map

node:
  publish_period_s: 1.0  # rt/static_map/octomap at most this often, only when the map changed
  log_period_s: 1.0      # status line: grids received, cells integrated, map nodes, MB
  queue_depth: 4         # grids waiting for integration; the oldest is dropped when full
