# Radar-centric DOGM (Ronecker et al., Section III). SI units: m, s, m/s, rad.
# Read by rdogm::dogm::DogmParams::fromYamlFile; unknown keys and bad values are refused.

mode: radar_centric          # radar_centric (paper) | hsbof_rs (baseline HSBOF-RS: ray casting, no correction, no Dynablox, no range-rate births, global particle budget)

# Per-modification switches for ablations; each overrides the preset of `mode` when given.
modifications:
  ism: radar_fov                       # radar_fov (III-B-1 Radar-FOV-ISM) | ray_cast (Bresenham [26])
  rcs_weighting: true                  # eqs. 10-12 (part of the new state computation, both modes)
  measurement_correction: true         # eq. 14
  false_static_detection: true         # Radar-Dynablox (III-B-3)
  range_rate_particle_sampling: true   # radial birth velocity from the nearest range rate and the eq. 16 weight (III-B-4); off: uniform velocity, occupancy likelihood
  particles: dynamic_cells             # dynamic_cells (III-B-4: births in newly dynamic cells, per-cell resampling) | global_budget (HSBOF [4])
  eq17_particle_share: true            # not the paper's: eq. 17 turns static into dynamic by P(v != 0) x the particles' share D / (D + S) of the cell's occupied mass (stray particles leave static cells static); false = as printed, the baseline's (docs/algorithm.md 17)

grid:
  size_m: 100.0          # side of the square ego-centred grid (500 x 500 cells)
  resolution_m: 0.2      # cell side, paper IV-A
  recentre_cells: 1      # shift the grid once the ego is this many cells off-centre (1: always centred)
  max_ego_coordinate_m: 1.0e8  # an ego pose with |x| or |y| above this is skipped: beyond any Earth-fixed frame (UTM, ECEF); doubles keep cells exact to 1.5e-8 m here, sums of particle positions finite

ism:
  angular_bin_rad: 0.00872664626   # 0.5 deg: angular sectors of the FOV for the free-space boundary
  angular_sigma_factor: 2.0        # occupied footprint: +-2 sigma of the azimuth uncertainty (Werber [21])
  range_sigma_factor: 2.0          # occupied footprint: +-2 sigma of the range uncertainty
  implicit_free_max_range_m: 30.0  # implicit free space (Prophet [22]) in sectors without detection, capped here
  distance_gate_m: 3.0             # f_d(d) treated as 0 beyond this (f_d(3 m) = 0.0044)
  implicit_free_weight: 1.0        # evidence weight of implicit free space (sector without a return); 1 = as eq. 7
  ray_cast_p_occ: 0.8              # ray_cast ISM: occupancy evidence of each cell of a detection's range/azimuth footprint
  ray_cast_p_free: 0.35            # ray_cast ISM: free evidence of the cells on the ray in front of it

state:
  sigma_d_m: 1.0              # eq. 6, paper value
  vr_threshold_mps: 0.5       # |v_r| above it counts as moving (paper Fig. 4)
  vr_noise_floor_mps: 0.1     # lower bound of the range-rate noise in P(v_r != 0) = Phi((|v_r| - thr) / sigma)
  evidence_reference_rate_hz: 12.0 # a scan of a radar slower than this (measured rate f) counts as 12 / f scans of its evidence (unknown U -> U^(12/f)): the evidence rules were chosen at 13-20 Hz; 0 = off (docs/algorithm.md 7)
  free_to_dynamic: 1.0        # grid update: share of the conflict of a free prior with dynamic evidence (a moving detection where the cell was free) given to dynamic instead of unknown; docs/algorithm.md 7
  conflict_to_unknown: 1.0    # grid update: share of conflicting mass given to unknown (1 Yager, 0 Dempster); docs/algorithm.md 7
  free_mass_max: 1.0          # free evidence of one scan is at most this (a radar misses targets); 1 = eq. 7 as is
  occupied_hold_s: 0.2        # a miss within this time of an occupied measurement of the cell is no free evidence; 0 = off (docs/algorithm.md 6)

correction:
  s_l: 0.5                      # eq. 14, paper value
  d_l: 0.5                      # eq. 14, paper value
  velocity_threshold_mps: 0.5   # P(v != 0) of a cell from its mean particle speed: threshold
  velocity_sigma_mps: 0.5       # ... and softness of that step
  range_rate_gate_mps: 0.5      # the particles correct a cell only if their mean velocity along its line of sight is within this of its range rate (particles that smeared into a parked car's cells do not turn them dynamic); 0 = eq. 14 as printed (docs/algorithm.md 8)

multipath:                    # moving detections behind a static surface with a mover at their mirror image are ghosts (docs/algorithm.md 23)
  static_p_min: 0.0             # P(static) of a cell on the line of sight that makes a surface; 0 = off
  margin_m: 1.0                 # ... at least this far in front of the detection
  surface_radius_m: 1.0         # the surface's direction: principal axis of the static cells this close to the crossing
  partner_radius_m: 3.0         # ... and a mover (a moving detection of the scan or a dynamic cell) this close to its mirror image; 0: no mover needed
  partner_p_dynamic: 0.5        # ... a cell with at least this P(dynamic)
  min_grazing_angle_rad: 0.6108652  # 35 deg: a surface whose principal axis the line of sight meets at a flatter angle is no mirror (with a partner test); 0 = every surface

dynablox:
  # Times in seconds; each scan turns them into observation counts at its radar's measured scan
  # rate (scans since the filter started; 4 and 10 observations at 20 Hz). Before a radar's second
  # scan its rate is unknown and its scans convert nothing.
  t_static_s: 0.2         # T_static, the paper's "e.g., 4 cycles" at 20 Hz
  t_free_observations: 12 # T_free in observations: the wall-edge flicker it rejects alternates per scan (4 converted it; 0.6 s at 13.5 Hz = 8 did too, docs/algorithm.md 9)
  free_confidence: 0.95   # P(free) that counts as high-confidence free space (0.8 is reached right in front of walls)
  birth_max_speed_mps: 2.0  # speed bound of particles born in converted cells (slow objects: pedestrians)
  neighbour_static_s: 0.5     # Dynablox ever-free rule: a cell static this long clears its neighbours' free history; 0 = off (docs/algorithm.md 9)
  neighbour_radius_cells: 5   # Chebyshev radius of that neighbourhood
  neighbour_keeps_free_s: 0.0    # a free history this long survives the neighbour rule (0 = off)
  dynamic_keeps_free_history: true  # a dynamic cycle keeps the free history like an unknown one (false: clears it)
  neighbour_rule_chains: false   # a cell whose convertible free history the rule cleared spreads the rule in turn; false: only cells never free that long do
  implicit_free_counts: false # implicit free space (sector without a return) counts as free history; false: only free space in front of a return
  implicit_free_counts_below_mps: 0.5  # it counts while the ego is slower than this (m/s; 0 = never): a standing radar keeps one view of a cell

particles:
  max_particles: 200000              # hard cap of the pool (births beyond it are refused and counted)
  birth_per_cell: 8                  # particles created in each newly dynamic cell (keeps the pool near the paper's < 10k)
  birth_decision: argmax             # a cell is dynamic for the births when: argmax (dynamic the most probable of the four states) | pignistic (more dynamic than free and than static mass; docs/algorithm.md 10)
  birth_max_distance_m: 0.5          # births only in cells within this distance of their detection
  birth_fit_share: 0.75              # share of births with the tangential velocity of a range-rate fit (docs/algorithm.md 11); 0 = all from the uniform prior
  birth_fit_radius_m: 2.0            # the fit uses the moving detections this close to the cell's detection
  birth_fit_max_sigma_mps: 5.0       # ... and only when its tangential 1-sigma is below this
  birth_tangential_max_mps: 12.0     # births without the fit: tangential speed uniform within +-this (0: up to max_speed_mps)
  max_per_cell: 32                   # resampling keeps at most this many per cell
  min_cell_dynamic: 0.05             # cells with P(dyn) below this lose their particles
  max_speed_mps: 30.0                # bound of sampled and predicted velocities [29]
  range_rate_sigma_mps: 0.5          # f_r of eq. 16 (pdf of the range-rate difference) and radial birth spread
  epsilon: 0.01                      # eq. 16 epsilon
  weight_gate_m: 3.0                 # eq. 16 is applied to cells with a detection this close
  position_noise_m_per_sqrt_s: 0.1   # process noise of the constant-velocity prediction
  velocity_noise_mps_per_sqrt_s: 1.0 # process noise of the constant-velocity prediction
  global_budget: 1500                # particles: global_budget (HSBOF): size of the particle set after each resampling (the paper's HSBOF-RS counts 1164 and 2145, Table I)
  global_birth_share: 0.1            # ... share of it born anew per update, in proportion to new-born dynamic mass (public DOGMs: 10 %)
  global_birth_probability: 0.02     # ... p_B: new-born share of the dynamic mass of a cell that particles predicted into (Nuss [7])
  global_birth_max_speed_mps: 30.0   # ... bound of the births' uniform velocity prior (the filter's max_speed_mps)

prediction:
  reference_dt_s: 0.1        # time step the entries of eq. 17 refer to; other dt use powers of dt / this
  free_to_unknown: 0.1       # eq. 17, row 1 column 2 (paper value)
  static_to_unknown: 0.1     # eq. 17, row 1 column 3 (paper value)
  dynamic_to_unknown: 0.05   # eq. 17, row 1 column 4 (paper value)

time:
  max_gap_s: 1.0                 # a larger forward jump between scans resets the filter
  max_detections: 20000          # larger scans are decimated deterministically (counted in the result)
  min_state_probability: 0.0001  # floor of every state after an update (keeps cells responsive)

compute:
  threads: 1                     # 2: the prediction runs on a second thread beside the ISM (same results; dogm_node / dogm_eval --threads)

output:                          # dogm_node's publication cadence in scan time (dogm_eval scores every scan; docs/interfaces.md)
  grid_rate_hz: 20.0             # rt/dogm/grid at most this often; 0 = after every update
  objects: with_grid             # with_grid: objects and markers of each published grid; every_scan: of every scan
  occupancy_rate_hz: 2.0         # rt/dogm/occupancy at most this often, from published grids; 0 = with every grid
