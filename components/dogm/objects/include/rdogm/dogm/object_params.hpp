// Parameters of the object extraction. One home for every value: config/objects.yaml; the defaults
// below are that file's values (tests/common/config_test.cpp fails when the two differ). SI units:
// metres, seconds, m/s.
#pragma once

#include <cstddef>
#include <string>

#include "rdogm/dogm/params.hpp"  // ConfigError

namespace YAML {
class Node;
}

namespace rdogm::dogm {

/// Which cells and particles go into the clustering.
struct ObjectCellParams {
  double min_p_dynamic = 0.0;       ///< besides argmax = dynamic, P(dyn) must reach this
  double min_cell_speed_mps = 0.0;  ///< cells whose mean particle speed is lower are left out
  /// A dynamic cell is gathered only when it, or a cell within occupied_radius_m of it
  /// (Chebyshev), was measured occupied within this time (0: off; a grid without
  /// CellGrid::last_occupied_us is not filtered).
  double max_since_occupied_s = 0.3;
  double occupied_radius_m = 1.0;
};

/// What HDBSCAN* clusters.
enum class ClusterUnit {
  kCells,      ///< one point per dynamic cell (its particles' mean position), weighed by its
               ///< particle count: the particle clustering with each cell's particles merged
  kParticles,  ///< every particle of the dynamic cells (up to max_points)
};

/// HDBSCAN* over particle positions (rdogm::cluster::HdbscanParams, see evaluation_metrics.md).
/// min_cluster_size and min_samples count particles in both units.
struct ObjectClusterParams {
  ClusterUnit unit = ClusterUnit::kCells;
  int min_cluster_size = 30;
  int min_samples = 10;
  bool leaf_selection = false;  ///< false: excess of mass
  bool allow_single_cluster = true;
  double root_member_max_distance_m = 1.0;
  double distance_floor_m = 0.2;
  std::size_t max_points = 6000;  ///< subsampling cap on the clustered points (0: none)
  double min_membership = 0.0;    ///< particles with a lower membership probability are dropped
};

/// Which clusters become objects.
struct ObjectFilterParams {
  int min_cells = 2;            ///< distinct grid cells of the cluster
  int min_particles = 20;       ///< particles of the cluster
  double min_speed_mps = 0.5;   ///< weighted mean particle speed of the cluster
  double max_length_m = 100.0;  ///< longer clusters are dropped (implausible)
  double max_velocity_std_mps =
      1000.0;  ///< clusters with a wider particle velocity spread are dropped
  /// Clusters whose velocity spread exceeds this multiple of their speed are dropped: the tested
  /// particles of a moving object agree on its motion; a smear of particles with random
  /// velocities has a speed well below its spread. Spread and speed are those of the particles
  /// the velocity comes from (ObjectVelocityParams); a cluster of newborn particles only is not
  /// judged (their tangential velocities are prior draws). 0 = off.
  double max_velocity_spread_ratio = 1.0;
  double min_mass = 6.0;            ///< summed particle weight of the cluster
  double min_mean_p_dynamic = 0.5;  ///< mean P(dyn) of the cluster's cells
};

/// The object's velocity: weighted mean velocity of the cluster's particles at least
/// min_particle_age_s old (all particles when none is). A newborn particle's tangential velocity
/// is a draw from the birth prior, not yet tested by a prediction and a weight update.
struct ObjectVelocityParams {
  double min_particle_age_s = 0.5;  ///< 0 = every particle of the cluster
};

/// Confidence (score) from particle age and weight, see docs/objects.md:
/// score = age_share · (1 − exp(−age / age_tau_s)) + (1 − age_share) · (1 − exp(−mass / mass_tau)).
struct ObjectScoreParams {
  double age_tau_s = 0.5;  ///< weighted mean particle age at which the age term is 1 − 1/e
  double mass_tau =
      20.0;  ///< summed particle weight (≈ dynamic cells) at which the mass term is 1 − 1/e
  double age_share = 0.1;  ///< weight of the age term, in [0, 1]
};

/// Class rule from the track's smoothed extent and speed (first rule that matches wins):
/// 1. speed < pedestrian_max_speed_mps and length < pedestrian_max_length_m → pedestrian
/// 2. speed < group_max_speed_mps and length < group_max_length_m → pedestrian_group
/// 3. length ≥ large_min_length_m → large_vehicle
/// 4. speed < two_wheeler_max_speed_mps, or length < two_wheeler_max_length_m and
///    width < two_wheeler_max_width_m → two_wheeler
/// 5. otherwise car.
struct ObjectClassParams {
  double large_min_length_m = 14.0;
  double pedestrian_max_speed_mps = 2.5;
  double pedestrian_max_length_m = 3.0;
  double group_max_speed_mps = 2.5;
  double group_max_length_m = 30.0;
  double two_wheeler_max_length_m = 2.6;
  double two_wheeler_max_width_m = 1.2;
  double two_wheeler_max_speed_mps = 5.0;  ///< 0: no speed rule (extent only)
};

/// Frame-to-frame association (stable ids, age) and smoothing.
struct ObjectTrackingParams {
  double gate_m = 2.5;          ///< max distance of a cluster to a track's predicted centre
  double max_coast_s = 0.5;     ///< a track not seen for longer is deleted
  /// Time constant of the EMA of the track's length/width/speed (class rule): each update weighs
  /// the new value 1 - exp(-dt / extent_tau_s), dt the time since the track's last update.
  double extent_tau_s = 0.046;
  bool keep_max_extent = true;  ///< the class rule uses the larger of EMA and the current extent
  /// Motion proof: an object is reported only when its track's centre moved over the last
  /// motion_window_s at ≥ max(motion_min_speed_mps, motion_min_ratio · its particle speed).
  /// Clusters of false dynamic cells on static structure claim a speed but do not move.
  /// 0 disables the check.
  double motion_window_s = 0.3;
  double motion_min_ratio = 0.5;
  double motion_min_speed_mps = 0.3;
  /// Report tracks younger than motion_window_s (not yet provable).
  bool report_unproven = false;
  /// Doppler proof of a young track: reported before the motion window once its cluster held, for
  /// this much frame time (each frame counts the time since the previous one), a cell measured
  /// occupied within doppler_window_s by a detection with |range rate| >=
  /// doppler_min_speed_mps (0: off). Static structure has no such range rate.
  double doppler_proof_s = 0.12;
  double doppler_min_speed_mps = 1.0;
  double doppler_window_s = 0.1;
  /// Vacated proof of a track without the radar's evidence of motion (its cluster did not hold,
  /// for doppler_proof_s of frame time, a cell measured occupied within doppler_window_s by a
  /// detection with |range rate| >= vacate_doppler_min_speed_mps): reported only once no cell
  /// within vacate_radius_m of where its centre was vacate_window_s ago has been measured occupied
  /// within the last vacate_since_s; once proven it stays proven. A mover leaves its cells; the
  /// patches of false dynamic cells on static structure are short-lived and stay on occupied cells.
  /// vacate_window_s 0 = off.
  double vacate_window_s = 2.0;
  double vacate_radius_m = 0.4;
  double vacate_since_s = 0.3;
  double vacate_doppler_min_speed_mps = 0.5;
  /// Every look-back window (cells.max_since_occupied_s, doppler_window_s, motion_window_s,
  /// vacate_window_s, vacate_since_s, max_coast_s) is at least this many scan periods of the
  /// slowest radar, as the filter measured them: the previous scan of a 2 Hz radar stays inside the
  /// windows. 0 = the windows as written.
  double min_scan_periods = 1.2;
};

struct ObjectParams {
  ObjectCellParams cells;
  ObjectClusterParams cluster;
  ObjectFilterParams filter;
  ObjectVelocityParams velocity;
  ObjectScoreParams score;
  ObjectClassParams classes;
  ObjectTrackingParams tracking;

  /// Reads config/objects.yaml (or another file of its layout); absent keys keep the defaults.
  /// With `log`, every key read is recorded with the value in effect (tests/common).
  static ObjectParams fromYamlFile(const std::string& path, config::KeyLog* log = nullptr);
  static ObjectParams fromYaml(const YAML::Node& root);
  static ObjectParams fromYaml(const YAML::Node& root, const config::Source& source);
  /// Throws ConfigError naming the key of the first bad value.
  void validate() const;
};

}  // namespace rdogm::dogm
