# Object extraction from the dynamic grid (rdogm::dogm::ObjectParams::fromYamlFile).
# HDBSCAN* over the particles of the dynamic cells; see docs/objects.md. SI units: m, s, m/s.
# Unknown keys and bad values are refused, naming the key.

cells:
  min_p_dynamic: 0.0        # besides argmax = dynamic, P(dyn) must reach this
  min_cell_speed_mps: 0.0   # cells whose weighted mean particle speed is lower are left out
  max_since_occupied_s: 0.3 # only cells measured occupied within this time, or near such a cell (docs/objects.md); 0 = off
  occupied_radius_m: 1.0    # "near": Chebyshev distance to that cell

cluster:                    # rdogm::cluster::HdbscanParams (docs/evaluation_metrics.md)
  unit: cells               # cells: one point per dynamic cell weighed by its particle count | particles (docs/objects.md)
  min_cluster_size: 30      # particles (with unit cells; 20 with unit particles)
  min_samples: 10           # k of the core distance (counting the point itself)
  selection: eom            # eom (excess of mass) | leaf
  allow_single_cluster: true        # one object in view must not become noise
  root_member_max_distance_m: 1.0   # about the largest particle spacing inside one object
  distance_floor_m: 0.2             # one cell: resampled duplicate particles stay finite
  max_points: 6000                  # subsample above this many clustered points (0: never)
  min_membership: 0.0               # drop particles with a lower HDBSCAN* membership probability

filter:
  min_cells: 2              # distinct grid cells of a cluster
  min_particles: 20         # particles of a cluster
  min_speed_mps: 0.5        # weighted mean particle speed of a cluster (paper Fig. 4: 0.5 m/s)
  max_length_m: 100.0       # longer clusters are dropped (the crossing car's particle smear reaches 25 m)
  max_velocity_std_mps: 1000.0  # particle velocity spread (RMS per axis); not selective in the simulation
  max_velocity_spread_ratio: 1.0  # drop clusters whose velocity spread > this × speed (both over the tested particles of the velocity); 0 = off
  min_mass: 6.0             # summed particle weight (≈ 8 cells at P(dyn) 0.75): drops false dynamic specks
  min_mean_p_dynamic: 0.50  # mean P(dyn) of the cluster's cells (the pedestrian's clusters: 0.50-0.70)

velocity:
  min_particle_age_s: 0.5   # object velocity from particles at least this old (newborn: untested birth draws); 0 = all

score:                      # score = s·(1 − exp(−age/age_tau_s)) + (1 − s)·(1 − exp(−mass/mass_tau))
  age_tau_s: 0.5            # weighted mean particle age
  mass_tau: 20.0            # summed particle weight (sum of the cells' P(dyn))
  age_share: 0.1            # s (age is a weak, even inverted, cue in the simulation: docs/objects.md)

classes:                    # first matching rule wins (docs/objects.md); speed = track's smoothed speed
  pedestrian_max_speed_mps: 2.5     # 1. speed < this and length < pedestrian_max_length_m → pedestrian
  pedestrian_max_length_m: 3.0      #    (matched pedestrian clusters: median 1.6 m crossing, 2.6 m urban)
  group_max_speed_mps: 2.5          # 2. speed < this and length < group_max_length_m → pedestrian_group
  group_max_length_m: 30.0          #    (slow clusters are inflated by nearby false dynamic cells)
  large_min_length_m: 14.0          # 3. length >= this → large_vehicle (car clusters reach 5-25 m: smear)
  two_wheeler_max_length_m: 2.6     # 4. length < this and width < two_wheeler_max_width_m → two_wheeler
  two_wheeler_max_width_m: 1.2
  two_wheeler_max_speed_mps: 5.0    #    or speed < this (after rules 1-3: bicycles; urban cyclists 3-3.5 m/s); 0 = off
                                    # 5. otherwise car

tracking:
  gate_m: 2.5               # cluster ↔ predicted track centre association gate
  max_coast_s: 0.5          # tracks unseen for longer are deleted (their id is not reused)
  extent_tau_s: 0.046       # time constant of the EMA of the track's length, width and speed (class rule; 0 = none); weight 0.2 per update at 98 Hz
  keep_max_extent: true     # class rule uses max(EMA, current extent)
  # Motion proof: report an object only when its track centre moved over the last motion_window_s
  # at >= max(motion_min_speed_mps, motion_min_ratio * particle speed). False dynamic cells on static
  # structure carry particle velocities but their clusters stay put. motion_window_s 0 disables it.
  motion_window_s: 0.3
  motion_min_ratio: 0.5
  motion_min_speed_mps: 0.3
  report_unproven: false    # report tracks younger than the window (motion not yet provable)
  # Doppler proof: a younger track is reported once its cluster held, for doppler_proof_s of frame
  # time (12 frames at 98 Hz), a cell measured occupied within doppler_window_s by a detection with
  # |range rate| >= doppler_min_speed_mps (static structure has none; docs/objects.md). 0 = off.
  doppler_proof_s: 0.12
  doppler_min_speed_mps: 1.0
  doppler_window_s: 0.1
  # Vacated proof: a track whose cluster never held, for doppler_proof_s, a cell hit within
  # doppler_window_s by a detection with |range rate| >= vacate_doppler_min_speed_mps is reported
  # only once no cell within vacate_radius_m of where its centre was vacate_window_s ago was
  # measured occupied in the last vacate_since_s (a mover leaves its cells; false dynamic patches
  # on static structure are short-lived and stay on occupied cells; docs/objects.md step 6).
  # vacate_window_s 0 = off.
  vacate_window_s: 2.0
  vacate_radius_m: 0.4
  vacate_since_s: 0.3
  vacate_doppler_min_speed_mps: 0.5
  # Every look-back window above (cells.max_since_occupied_s, doppler_window_s, motion_window_s,
  # vacate_window_s, vacate_since_s, max_coast_s) is at least this many scan periods of the slowest
  # radar as the filter measures them (0.6 s at nuScenes' 2 Hz key frames; none of them changes at
  # 13 Hz or faster). 0 = as written.
  min_scan_periods: 1.2
