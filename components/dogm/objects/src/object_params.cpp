#include "rdogm/dogm/object_params.hpp"

#include <yaml-cpp/yaml.h>

#include "rdogm/common/config.hpp"

#include <cmath>

namespace rdogm::dogm {
namespace {

constexpr const char* kConfig = "objects config";

[[noreturn]] void fail(const std::string& key, const std::string& problem) {
  throw ConfigError(kConfig, "", key, problem);
}

void positive(const char* key, double v) {
  if (!std::isfinite(v) || v <= 0.0) fail(key, "must be a finite number > 0");
}
void nonNegative(const char* key, double v) {
  if (!std::isfinite(v) || v < 0.0) fail(key, "must be a finite number >= 0");
}
void unit(const char* key, double v) {
  if (!std::isfinite(v) || v < 0.0 || v > 1.0) fail(key, "must be in [0, 1]");
}

}  // namespace

ObjectParams ObjectParams::fromYamlFile(const std::string& path, config::KeyLog* log) {
  return config::readFile(kConfig, path, log, [](const YAML::Node& root, const config::Source& s) {
    return fromYaml(root, s);
  });
}

ObjectParams ObjectParams::fromYaml(const YAML::Node& root) {
  const config::Source source{kConfig, "", nullptr};
  return fromYaml(root, source);
}

ObjectParams ObjectParams::fromYaml(const YAML::Node& root, const config::Source& source) {
  ObjectParams p;
  config::Section r(root, source);
  {
    config::Section s = r.sub("cells");
    s.get("min_p_dynamic", p.cells.min_p_dynamic);
    s.get("min_cell_speed_mps", p.cells.min_cell_speed_mps);
    s.get("max_since_occupied_s", p.cells.max_since_occupied_s);
    s.get("occupied_radius_m", p.cells.occupied_radius_m);
    s.finish();
  }
  {
    config::Section s = r.sub("cluster");
    std::string unit = p.cluster.unit == ClusterUnit::kCells ? "cells" : "particles";
    s.get("unit", unit);
    if (unit == "cells") {
      p.cluster.unit = ClusterUnit::kCells;
    } else if (unit == "particles") {
      p.cluster.unit = ClusterUnit::kParticles;
    } else {
      s.fail("unit", "must be 'cells' or 'particles' (got '" + unit + "')");
    }
    s.get("min_cluster_size", p.cluster.min_cluster_size);
    s.get("min_samples", p.cluster.min_samples);
    std::string sel = p.cluster.leaf_selection ? "leaf" : "eom";
    s.get("selection", sel);
    if (sel == "leaf") {
      p.cluster.leaf_selection = true;
    } else if (sel == "eom") {
      p.cluster.leaf_selection = false;
    } else {
      s.fail("selection", "must be 'eom' or 'leaf' (got '" + sel + "')");
    }
    s.get("allow_single_cluster", p.cluster.allow_single_cluster);
    s.get("root_member_max_distance_m", p.cluster.root_member_max_distance_m);
    s.get("distance_floor_m", p.cluster.distance_floor_m);
    s.get("max_points", p.cluster.max_points);
    s.get("min_membership", p.cluster.min_membership);
    s.finish();
  }
  {
    config::Section s = r.sub("filter");
    s.get("min_cells", p.filter.min_cells);
    s.get("min_particles", p.filter.min_particles);
    s.get("min_speed_mps", p.filter.min_speed_mps);
    s.get("max_length_m", p.filter.max_length_m);
    s.get("max_velocity_std_mps", p.filter.max_velocity_std_mps);
    s.get("max_velocity_spread_ratio", p.filter.max_velocity_spread_ratio);
    s.get("min_mass", p.filter.min_mass);
    s.get("min_mean_p_dynamic", p.filter.min_mean_p_dynamic);
    s.finish();
  }
  {
    config::Section s = r.sub("velocity");
    s.get("min_particle_age_s", p.velocity.min_particle_age_s);
    s.finish();
  }
  {
    config::Section s = r.sub("score");
    s.get("age_tau_s", p.score.age_tau_s);
    s.get("mass_tau", p.score.mass_tau);
    s.get("age_share", p.score.age_share);
    s.finish();
  }
  {
    config::Section s = r.sub("classes");
    s.get("large_min_length_m", p.classes.large_min_length_m);
    s.get("pedestrian_max_speed_mps", p.classes.pedestrian_max_speed_mps);
    s.get("pedestrian_max_length_m", p.classes.pedestrian_max_length_m);
    s.get("group_max_speed_mps", p.classes.group_max_speed_mps);
    s.get("group_max_length_m", p.classes.group_max_length_m);
    s.get("two_wheeler_max_length_m", p.classes.two_wheeler_max_length_m);
    s.get("two_wheeler_max_width_m", p.classes.two_wheeler_max_width_m);
    s.get("two_wheeler_max_speed_mps", p.classes.two_wheeler_max_speed_mps);
    s.finish();
  }
  {
    config::Section s = r.sub("tracking");
    s.get("gate_m", p.tracking.gate_m);
    s.get("max_coast_s", p.tracking.max_coast_s);
    s.get("extent_tau_s", p.tracking.extent_tau_s);
    s.get("keep_max_extent", p.tracking.keep_max_extent);
    s.get("motion_window_s", p.tracking.motion_window_s);
    s.get("motion_min_ratio", p.tracking.motion_min_ratio);
    s.get("motion_min_speed_mps", p.tracking.motion_min_speed_mps);
    s.get("report_unproven", p.tracking.report_unproven);
    s.get("doppler_proof_s", p.tracking.doppler_proof_s);
    s.get("doppler_min_speed_mps", p.tracking.doppler_min_speed_mps);
    s.get("doppler_window_s", p.tracking.doppler_window_s);
    s.get("vacate_window_s", p.tracking.vacate_window_s);
    s.get("vacate_radius_m", p.tracking.vacate_radius_m);
    s.get("vacate_since_s", p.tracking.vacate_since_s);
    s.get("vacate_doppler_min_speed_mps", p.tracking.vacate_doppler_min_speed_mps);
    s.get("min_scan_periods", p.tracking.min_scan_periods);
    s.finish();
  }
  r.finish();
  p.validate();
  return p;
}

void ObjectParams::validate() const {
  unit("cells.min_p_dynamic", cells.min_p_dynamic);
  nonNegative("cells.min_cell_speed_mps", cells.min_cell_speed_mps);
  nonNegative("cells.max_since_occupied_s", cells.max_since_occupied_s);
  nonNegative("cells.occupied_radius_m", cells.occupied_radius_m);
  if (cells.max_since_occupied_s > 3600.0) fail("cells.max_since_occupied_s", "must be <= 3600");
  if (cells.occupied_radius_m > 50.0) fail("cells.occupied_radius_m", "must be <= 50");
  if (cluster.min_cluster_size < 2) fail("cluster.min_cluster_size", "must be >= 2");
  if (cluster.min_samples < 0) fail("cluster.min_samples", "must be >= 0");
  nonNegative("cluster.root_member_max_distance_m", cluster.root_member_max_distance_m);
  positive("cluster.distance_floor_m", cluster.distance_floor_m);
  if (cluster.max_points != 0 &&
      cluster.max_points < 2 * static_cast<std::size_t>(cluster.min_cluster_size)) {
    fail("cluster.max_points", "must be 0 or >= 2 * min_cluster_size");
  }
  unit("cluster.min_membership", cluster.min_membership);
  if (filter.min_cells < 1) fail("filter.min_cells", "must be >= 1");
  if (filter.min_particles < 1) fail("filter.min_particles", "must be >= 1");
  nonNegative("filter.min_speed_mps", filter.min_speed_mps);
  positive("filter.max_length_m", filter.max_length_m);
  positive("filter.max_velocity_std_mps", filter.max_velocity_std_mps);
  nonNegative("filter.max_velocity_spread_ratio", filter.max_velocity_spread_ratio);
  nonNegative("filter.min_mass", filter.min_mass);
  unit("filter.min_mean_p_dynamic", filter.min_mean_p_dynamic);
  nonNegative("velocity.min_particle_age_s", velocity.min_particle_age_s);
  positive("score.age_tau_s", score.age_tau_s);
  positive("score.mass_tau", score.mass_tau);
  unit("score.age_share", score.age_share);
  positive("classes.large_min_length_m", classes.large_min_length_m);
  nonNegative("classes.pedestrian_max_speed_mps", classes.pedestrian_max_speed_mps);
  nonNegative("classes.pedestrian_max_length_m", classes.pedestrian_max_length_m);
  nonNegative("classes.group_max_speed_mps", classes.group_max_speed_mps);
  nonNegative("classes.group_max_length_m", classes.group_max_length_m);
  nonNegative("classes.two_wheeler_max_length_m", classes.two_wheeler_max_length_m);
  nonNegative("classes.two_wheeler_max_width_m", classes.two_wheeler_max_width_m);
  nonNegative("classes.two_wheeler_max_speed_mps", classes.two_wheeler_max_speed_mps);
  positive("tracking.gate_m", tracking.gate_m);
  nonNegative("tracking.max_coast_s", tracking.max_coast_s);
  nonNegative("tracking.doppler_proof_s", tracking.doppler_proof_s);
  nonNegative("tracking.doppler_min_speed_mps", tracking.doppler_min_speed_mps);
  nonNegative("tracking.doppler_window_s", tracking.doppler_window_s);
  if (tracking.doppler_window_s > 3600.0) fail("tracking.doppler_window_s", "must be <= 3600");
  nonNegative("tracking.motion_window_s", tracking.motion_window_s);
  nonNegative("tracking.vacate_window_s", tracking.vacate_window_s);
  if (tracking.vacate_window_s > 60.0) fail("tracking.vacate_window_s", "must be <= 60");
  nonNegative("tracking.vacate_radius_m", tracking.vacate_radius_m);
  if (tracking.vacate_radius_m > 10.0) fail("tracking.vacate_radius_m", "must be <= 10");
  nonNegative("tracking.vacate_since_s", tracking.vacate_since_s);
  if (tracking.vacate_since_s > 60.0) fail("tracking.vacate_since_s", "must be <= 60");
  nonNegative("tracking.vacate_doppler_min_speed_mps", tracking.vacate_doppler_min_speed_mps);
  nonNegative("tracking.min_scan_periods", tracking.min_scan_periods);
  if (tracking.min_scan_periods > 100.0) fail("tracking.min_scan_periods", "must be <= 100");
  nonNegative("tracking.motion_min_ratio", tracking.motion_min_ratio);
  nonNegative("tracking.motion_min_speed_mps", tracking.motion_min_speed_mps);
  nonNegative("tracking.extent_tau_s", tracking.extent_tau_s);
}

}  // namespace rdogm::dogm
