// Parameters of the static map exporter: one struct, read from config/static_map.yaml (its one
// home). SI units: metres, seconds; probabilities in (0, 1).
#pragma once

#include <stdexcept>
#include <string>

#include "rdogm/common/config_error.hpp"

namespace YAML {
class Node;
}

namespace rdogm::static_map {

/// Refused configuration; what() names the file, the key and the problem.
using ConfigError = rdogm::ConfigError;

/// Voxel geometry of the map.
struct MapGeometry {
  double resolution_m =
      0.2;               ///< voxel side (--resolution overrides; a loaded FILE.bt keeps its own)
  double z_min_m = 0.0;  ///< height band: every static 2-D cell becomes a column of voxels
  double z_max_m = 2.0;  ///< whose centres lie in [z_min_m, z_max_m)
};

/// Which grid cells are evidence. A cell is static when P_static >= static_min_prob, free when
/// P_free >= free_min_prob, dynamic when P_dynamic is its largest probability; anything else is
/// unknown. Both thresholds are above 0.5, so the classes never overlap.
struct CellClassification {
  double static_min_prob = 0.7;
  double free_min_prob = 0.8;
};

/// OctoMap's per-voxel log-odds sensor model (octomap::OccupancyOcTreeBase).
struct SensorModel {
  double prob_hit = 0.7;         ///< one static observation of a column
  double prob_miss = 0.4;        ///< one free observation of a column already in the map
  double clamping_min = 0.1192;  ///< log-odds clamped to [logit(min), logit(max)]
  double clamping_max = 0.971;
  double occupancy_thres = 0.5;  ///< occupied when P >= this (the .bt file does not store it)
};

/// What makes the insertion cost grow with the changed cells and not with the map size.
struct UpdatePolicy {
  /// A world column is integrated at most once per this interval (grid time): successive DOGM
  /// grids are strongly correlated, so each one is not an independent observation.
  double min_cell_interval_s = 0.1;
  /// A column that is not yet in the map enters it only after this many consecutive static
  /// observations (isolated false-static cells of passing objects never enter).
  int min_static_observations = 3;
};

/// The DDS node's timing (static_map_exporter).
struct NodeParams {
  double publish_period_s = 1.0;  ///< rt/static_map/octomap at most this often, and only on change
  double log_period_s = 1.0;      ///< the status line
  int queue_depth = 4;  ///< grids waiting for integration; the oldest is dropped when full
};

struct StaticMapParams {
  MapGeometry map;
  CellClassification classify;
  SensorModel sensor;
  UpdatePolicy update;
  NodeParams node;

  /// Throws ConfigError naming the key for an unreadable file, unknown keys and bad values.
  /// Absent keys keep the defaults. With `log`, every key read is recorded with the value in
  /// effect (tests/common).
  static StaticMapParams fromYamlFile(const std::string& path, config::KeyLog* log = nullptr);
  static StaticMapParams fromYaml(const YAML::Node& root);
  static StaticMapParams fromYaml(const YAML::Node& root, const config::Source& source);
  /// Throws ConfigError naming the first key whose value is out of range.
  void validate() const;
};

}  // namespace rdogm::static_map
