#include "rdogm/dogm/params.hpp"

#include <yaml-cpp/yaml.h>

#include "rdogm/common/config.hpp"

#include <cmath>
#include <initializer_list>
#include <set>
#include <sstream>
#include <utility>

namespace rdogm::dogm {

const char* modeName(Mode m) { return m == Mode::kRadarCentric ? "radar_centric" : "hsbof_rs"; }
const char* ismName(IsmType t) { return t == IsmType::kRadarFov ? "radar_fov" : "ray_cast"; }
const char* objectsCadenceName(ObjectsCadence c) {
  return c == ObjectsCadence::kWithGrid ? "with_grid" : "every_scan";
}
const char* particleSchemeName(ParticleScheme s) {
  return s == ParticleScheme::kDynamicCells ? "dynamic_cells" : "global_budget";
}

DogmParams DogmParams::defaults() {
  DogmParams p;
  p.applyMode(Mode::kRadarCentric);
  return p;
}

void DogmParams::applyMode(Mode m) {
  mode = m;
  const bool rc = (m == Mode::kRadarCentric);
  ism.type = rc ? IsmType::kRadarFov : IsmType::kRayCast;
  state.rcs_weighting = true;  // part of the new state computation, used by both (IV-A)
  correction.enabled = rc;
  dynablox.enabled = rc;
  particles.range_rate_sampling = rc;
  particles.scheme = rc ? ParticleScheme::kDynamicCells : ParticleScheme::kGlobalBudget;
  // Not one of the paper's modifications but a reading of eq. 17 made for the radar-centric
  // filter (docs/algorithm.md 17); the baseline keeps eq. 17 as printed.
  prediction.moving_share_of_occupancy = rc;
}

std::vector<std::string> DogmParams::modificationsOffPreset() const {
  DogmParams preset = *this;
  preset.applyMode(mode);
  std::vector<std::string> off;
  if (ism.type != preset.ism.type) off.emplace_back("ism");
  if (state.rcs_weighting != preset.state.rcs_weighting) off.emplace_back("rcs_weighting");
  if (correction.enabled != preset.correction.enabled) off.emplace_back("measurement_correction");
  if (dynablox.enabled != preset.dynablox.enabled) off.emplace_back("false_static_detection");
  if (particles.range_rate_sampling != preset.particles.range_rate_sampling) {
    off.emplace_back("range_rate_particle_sampling");
  }
  if (particles.scheme != preset.particles.scheme) off.emplace_back("particles");
  if (prediction.moving_share_of_occupancy != preset.prediction.moving_share_of_occupancy) {
    off.emplace_back("eq17_particle_share");
  }
  return off;
}

std::string DogmParams::modeResetWarning(const std::string& tool,
                                         const std::string& cli_mode) const {
  std::string off;
  for (const std::string& k : modificationsOffPreset()) off += (off.empty() ? "" : ", ") + k;
  if (off.empty()) return off;
  return tool + ": warning: --mode " + cli_mode +
         " resets the config's modifications: switches that differ from its mode's preset (" + off +
         "); leave out --mode to run the config as written";
}

int DogmParams::gridCells() const {
  return static_cast<int>(std::lround(grid.size_m / grid.resolution_m));
}

namespace {

constexpr const char* kConfig = "dogm config";

[[noreturn]] void fail(const std::string& key, const std::string& problem) {
  throw ConfigError(kConfig, "", key, problem);
}

/// Reads the name of an enumerated value at `key` of `m` into `value` (kept when the key is
/// absent); a name outside `names` is refused with the list of the accepted ones.
template <typename E>
void getEnum(config::Section& m, const std::string& key,
             std::initializer_list<std::pair<const char*, E>> names, E& value) {
  std::string s, accepted;
  for (const auto& [name, v] : names) {
    if (v == value) s = name;
    accepted += (accepted.empty() ? "" : ", ") + std::string(name);
  }
  m.get(key, s);
  for (const auto& [name, v] : names) {
    if (s == name) {
      value = v;
      return;
    }
  }
  m.fail(key, "'" + s + "' is not one of " + accepted);
}

}  // namespace

DogmParams DogmParams::fromYaml(const YAML::Node& root) {
  const config::Source source{kConfig, "", nullptr};
  return fromYaml(root, source);
}

DogmParams DogmParams::fromYaml(const YAML::Node& root, const config::Source& source) {
  DogmParams p = defaults();
  config::Section r(root, source);
  Mode mode = p.mode;
  getEnum(r, "mode", {{"radar_centric", Mode::kRadarCentric}, {"hsbof_rs", Mode::kHsbofRs}}, mode);
  p.applyMode(mode);

  {  // explicit per-modification switches override the mode preset
    config::Section m = r.sub("modifications");
    getEnum(m, "ism", {{"radar_fov", IsmType::kRadarFov}, {"ray_cast", IsmType::kRayCast}},
            p.ism.type);
    m.get("rcs_weighting", p.state.rcs_weighting);
    m.get("measurement_correction", p.correction.enabled);
    m.get("false_static_detection", p.dynablox.enabled);
    m.get("range_rate_particle_sampling", p.particles.range_rate_sampling);
    getEnum(m, "particles",
            {{"dynamic_cells", ParticleScheme::kDynamicCells},
             {"global_budget", ParticleScheme::kGlobalBudget}},
            p.particles.scheme);
    m.get("eq17_particle_share", p.prediction.moving_share_of_occupancy);
    m.finish();
  }
  {
    config::Section m = r.sub("grid");
    m.get("size_m", p.grid.size_m);
    m.get("resolution_m", p.grid.resolution_m);
    m.get("recentre_cells", p.grid.recentre_cells);
    m.get("max_ego_coordinate_m", p.grid.max_ego_coordinate_m);
    m.finish();
  }
  {
    config::Section m = r.sub("ism");
    m.get("angular_bin_rad", p.ism.angular_bin_rad);
    m.get("angular_sigma_factor", p.ism.angular_sigma_factor);
    m.get("range_sigma_factor", p.ism.range_sigma_factor);
    m.get("implicit_free_max_range_m", p.ism.implicit_free_max_range_m);
    m.get("distance_gate_m", p.ism.distance_gate_m);
    m.get("implicit_free_weight", p.ism.implicit_free_weight);
    m.get("ray_cast_p_occ", p.ism.ray_cast_p_occ);
    m.get("ray_cast_p_free", p.ism.ray_cast_p_free);
    m.finish();
  }
  {
    config::Section m = r.sub("state");
    m.get("sigma_d_m", p.state.sigma_d_m);
    m.get("vr_threshold_mps", p.state.vr_threshold_mps);
    m.get("vr_noise_floor_mps", p.state.vr_noise_floor_mps);
    m.get("evidence_reference_rate_hz", p.state.evidence_reference_rate_hz);
    m.get("free_mass_max", p.state.free_mass_max);
    m.get("conflict_to_unknown", p.state.conflict_to_unknown);
    m.get("free_to_dynamic", p.state.free_to_dynamic);
    m.get("occupied_hold_s", p.state.occupied_hold_s);
    m.finish();
  }
  {
    config::Section m = r.sub("correction");
    m.get("s_l", p.correction.s_l);
    m.get("d_l", p.correction.d_l);
    m.get("velocity_threshold_mps", p.correction.velocity_threshold_mps);
    m.get("velocity_sigma_mps", p.correction.velocity_sigma_mps);
    m.get("range_rate_gate_mps", p.correction.range_rate_gate_mps);
    m.finish();
  }
  {
    config::Section m = r.sub("multipath");
    m.get("static_p_min", p.multipath.static_p_min);
    m.get("margin_m", p.multipath.margin_m);
    m.get("surface_radius_m", p.multipath.surface_radius_m);
    m.get("partner_radius_m", p.multipath.partner_radius_m);
    m.get("partner_p_dynamic", p.multipath.partner_p_dynamic);
    m.get("min_grazing_angle_rad", p.multipath.min_grazing_angle_rad);
    m.finish();
  }
  {
    config::Section m = r.sub("dynablox");
    m.get("t_static_s", p.dynablox.t_static_s);
    m.get("t_free_observations", p.dynablox.t_free_observations);
    m.get("free_confidence", p.dynablox.free_confidence);
    m.get("birth_max_speed_mps", p.dynablox.birth_max_speed_mps);
    m.get("neighbour_static_s", p.dynablox.neighbour_static_s);
    m.get("neighbour_radius_cells", p.dynablox.neighbour_radius_cells);
    m.get("implicit_free_counts", p.dynablox.implicit_free_counts);
    m.get("implicit_free_counts_below_mps", p.dynablox.implicit_free_counts_below_mps);
    m.get("neighbour_keeps_free_s", p.dynablox.neighbour_keeps_free_s);
    m.get("neighbour_rule_chains", p.dynablox.neighbour_rule_chains);
    m.get("dynamic_keeps_free_history", p.dynablox.dynamic_keeps_free_history);
    m.finish();
  }
  {
    config::Section m = r.sub("particles");
    long long max_particles = p.particles.max_particles;
    m.get("max_particles", max_particles);
    if (max_particles < 1 || max_particles > 50000000LL) {
      m.fail("max_particles", "must be in [1, 50000000]");
    }
    p.particles.max_particles = static_cast<std::uint32_t>(max_particles);
    m.get("birth_per_cell", p.particles.birth_per_cell);
    getEnum(m, "birth_decision",
            {{"argmax", BirthDecision::kArgmax}, {"pignistic", BirthDecision::kPignistic}},
            p.particles.birth_decision);
    m.get("birth_max_distance_m", p.particles.birth_max_distance_m);
    m.get("birth_fit_share", p.particles.birth_fit_share);
    m.get("birth_fit_radius_m", p.particles.birth_fit_radius_m);
    m.get("birth_fit_max_sigma_mps", p.particles.birth_fit_max_sigma_mps);
    m.get("birth_tangential_max_mps", p.particles.birth_tangential_max_mps);
    m.get("max_per_cell", p.particles.max_per_cell);
    m.get("min_cell_dynamic", p.particles.min_cell_dynamic);
    m.get("max_speed_mps", p.particles.max_speed_mps);
    m.get("range_rate_sigma_mps", p.particles.range_rate_sigma_mps);
    m.get("epsilon", p.particles.epsilon);
    m.get("weight_gate_m", p.particles.weight_gate_m);
    m.get("position_noise_m_per_sqrt_s", p.particles.position_noise_m_per_sqrt_s);
    m.get("velocity_noise_mps_per_sqrt_s", p.particles.velocity_noise_mps_per_sqrt_s);
    long long budget = p.particles.global_budget;
    m.get("global_budget", budget);
    if (budget < 1 || budget > 50000000LL) m.fail("global_budget", "must be in [1, 50000000]");
    p.particles.global_budget = static_cast<std::uint32_t>(budget);
    m.get("global_birth_share", p.particles.global_birth_share);
    m.get("global_birth_probability", p.particles.global_birth_probability);
    m.get("global_birth_max_speed_mps", p.particles.global_birth_max_speed_mps);
    m.finish();
  }
  {
    config::Section m = r.sub("prediction");
    m.get("reference_dt_s", p.prediction.reference_dt_s);
    m.get("free_to_unknown", p.prediction.free_to_unknown);
    m.get("static_to_unknown", p.prediction.static_to_unknown);
    m.get("dynamic_to_unknown", p.prediction.dynamic_to_unknown);
    m.finish();
  }
  {
    config::Section m = r.sub("time");
    m.get("max_gap_s", p.time.max_gap_s);
    long long max_det = p.time.max_detections;
    m.get("max_detections", max_det);
    if (max_det < 1 || max_det > 100000000LL) m.fail("max_detections", "must be in [1, 1e8]");
    p.time.max_detections = static_cast<std::uint32_t>(max_det);
    m.get("min_state_probability", p.time.min_state_probability);
    m.finish();
  }
  {
    config::Section m = r.sub("compute");
    long long threads = p.compute.threads;
    m.get("threads", threads);
    if (threads < 1 || threads > 2) m.fail("threads", "must be 1 or 2");
    p.compute.threads = static_cast<int>(threads);
    m.finish();
  }
  {
    config::Section m = r.sub("output");
    m.get("grid_rate_hz", p.output.grid_rate_hz);
    getEnum(m, "objects",
            {{"with_grid", ObjectsCadence::kWithGrid}, {"every_scan", ObjectsCadence::kEveryScan}},
            p.output.objects);
    m.get("occupancy_rate_hz", p.output.occupancy_rate_hz);
    m.finish();
  }
  r.finish();
  p.validate();
  return p;
}

DogmParams DogmParams::fromYamlFile(const std::string& path, config::KeyLog* log) {
  return config::readFile(kConfig, path, log, [](const YAML::Node& root, const config::Source& s) {
    return fromYaml(root, s);
  });
}

namespace {
void requireRange(const std::string& key, double v, double lo, double hi, bool lo_open = false) {
  if (!std::isfinite(v)) fail(key, "must be finite");
  const bool below = lo_open ? !(v > lo) : !(v >= lo);
  if (below || !(v <= hi)) {
    std::ostringstream s;
    s << "value " << v << " outside " << (lo_open ? "(" : "[") << lo << ", " << hi << "]";
    fail(key, s.str());
  }
}
}  // namespace

void DogmParams::validate() const {
  constexpr double kBig = 1e9;
  requireRange("grid.resolution_m", grid.resolution_m, 0.0, 10.0, true);
  requireRange("grid.size_m", grid.size_m, grid.resolution_m, 1e5);
  const double cells = grid.size_m / grid.resolution_m;
  if (std::fabs(cells - std::round(cells)) > 1e-6 * cells) {
    fail("grid.size_m", "must be a whole multiple of grid.resolution_m");
  }
  if (cells > 20000) fail("grid.size_m", "more than 20000 cells per side");
  if (grid.recentre_cells < 1 || grid.recentre_cells > cells / 4) {
    fail("grid.recentre_cells", "must be in [1, cells per side / 4]");
  }
  requireRange("grid.max_ego_coordinate_m", grid.max_ego_coordinate_m, grid.size_m, 1e12);
  requireRange("ism.angular_bin_rad", ism.angular_bin_rad, 1e-5, 0.5);
  requireRange("ism.angular_sigma_factor", ism.angular_sigma_factor, 0.0, 10.0);
  requireRange("ism.range_sigma_factor", ism.range_sigma_factor, 0.0, 10.0);
  requireRange("ism.implicit_free_max_range_m", ism.implicit_free_max_range_m, 0.0, kBig);
  requireRange("ism.distance_gate_m", ism.distance_gate_m, 0.0, 1000.0);
  requireRange("ism.implicit_free_weight", ism.implicit_free_weight, 0.0, 1.0);
  requireRange("ism.ray_cast_p_occ", ism.ray_cast_p_occ, 0.0, 1.0);
  requireRange("ism.ray_cast_p_free", ism.ray_cast_p_free, 0.0, 1.0);
  requireRange("state.sigma_d_m", state.sigma_d_m, 0.0, 100.0, true);
  requireRange("state.vr_threshold_mps", state.vr_threshold_mps, 0.0, 100.0);
  requireRange("state.vr_noise_floor_mps", state.vr_noise_floor_mps, 0.0, 100.0, true);
  requireRange("state.free_mass_max", state.free_mass_max, 0.0, 1.0);
  requireRange("state.evidence_reference_rate_hz", state.evidence_reference_rate_hz, 0.0, 1000.0);
  requireRange("state.conflict_to_unknown", state.conflict_to_unknown, 0.0, 1.0);
  requireRange("state.free_to_dynamic", state.free_to_dynamic, 0.0, 1.0);
  requireRange("state.occupied_hold_s", state.occupied_hold_s, 0.0, 10.0);
  requireRange("correction.s_l", correction.s_l, 0.0, 1.0);
  requireRange("correction.d_l", correction.d_l, 0.0, 1.0);
  requireRange("correction.velocity_threshold_mps", correction.velocity_threshold_mps, 0.0, 100.0);
  requireRange("correction.velocity_sigma_mps", correction.velocity_sigma_mps, 0.0, 100.0, true);
  requireRange("correction.range_rate_gate_mps", correction.range_rate_gate_mps, 0.0, 100.0);
  requireRange("multipath.static_p_min", multipath.static_p_min, 0.0, 1.0);
  requireRange("multipath.margin_m", multipath.margin_m, 0.0, 1000.0);
  requireRange("multipath.surface_radius_m", multipath.surface_radius_m, 0.0, 10.0);
  requireRange("multipath.partner_radius_m", multipath.partner_radius_m, 0.0, 100.0);
  requireRange("multipath.partner_p_dynamic", multipath.partner_p_dynamic, 0.0, 1.0);
  requireRange("multipath.min_grazing_angle_rad", multipath.min_grazing_angle_rad, 0.0, 1.5707963);
  requireRange("dynablox.t_static_s", dynablox.t_static_s, 0.0, 60.0, true);
  if (dynablox.t_free_observations < 0 || dynablox.t_free_observations > 250) {
    fail("dynablox.t_free_observations", "must be in [0, 250]");
  }
  requireRange("dynablox.free_confidence", dynablox.free_confidence, 0.0, 1.0, true);
  requireRange("dynablox.birth_max_speed_mps", dynablox.birth_max_speed_mps, 0.0, 1000.0, true);
  requireRange("dynablox.neighbour_static_s", dynablox.neighbour_static_s, 0.0, 60.0);
  requireRange("dynablox.neighbour_keeps_free_s", dynablox.neighbour_keeps_free_s, 0.0, 60.0);
  requireRange("dynablox.implicit_free_counts_below_mps", dynablox.implicit_free_counts_below_mps,
               0.0, 100.0);
  if (dynablox.neighbour_radius_cells < 1 || dynablox.neighbour_radius_cells > 10) {
    fail("dynablox.neighbour_radius_cells", "must be in [1, 10]");
  }
  if (particles.max_particles < 1 || particles.max_particles > 50000000u) {
    fail("particles.max_particles", "must be in [1, 50000000]");
  }
  if (particles.birth_per_cell < 1 || particles.birth_per_cell > 10000) {
    fail("particles.birth_per_cell", "must be in [1, 10000]");
  }
  if (particles.max_per_cell < 1 || particles.max_per_cell > 100000) {
    fail("particles.max_per_cell", "must be in [1, 100000]");
  }
  requireRange("particles.birth_max_distance_m", particles.birth_max_distance_m, 0.0, 100.0);
  requireRange("particles.birth_fit_share", particles.birth_fit_share, 0.0, 1.0);
  requireRange("particles.birth_fit_radius_m", particles.birth_fit_radius_m, 0.0, 100.0);
  requireRange("particles.birth_fit_max_sigma_mps", particles.birth_fit_max_sigma_mps, 0.0, 1000.0);
  requireRange("particles.birth_tangential_max_mps", particles.birth_tangential_max_mps, 0.0,
               1000.0);
  requireRange("particles.min_cell_dynamic", particles.min_cell_dynamic, 0.0, 1.0);
  requireRange("particles.max_speed_mps", particles.max_speed_mps, 0.0, 1000.0, true);
  requireRange("particles.range_rate_sigma_mps", particles.range_rate_sigma_mps, 0.0, 100.0, true);
  requireRange("particles.epsilon", particles.epsilon, 0.0, 1.0);
  if (!(particles.epsilon < 1.0)) fail("particles.epsilon", "must be below 1");
  requireRange("particles.weight_gate_m", particles.weight_gate_m, 0.0, 1000.0, true);
  requireRange("particles.position_noise_m_per_sqrt_s", particles.position_noise_m_per_sqrt_s, 0.0,
               100.0);
  requireRange("particles.velocity_noise_mps_per_sqrt_s", particles.velocity_noise_mps_per_sqrt_s,
               0.0, 100.0);
  if (particles.global_budget < 1 || particles.global_budget > particles.max_particles) {
    fail("particles.global_budget", "must be in [1, particles.max_particles]");
  }
  requireRange("particles.global_birth_share", particles.global_birth_share, 0.0, 1.0);
  requireRange("particles.global_birth_probability", particles.global_birth_probability, 0.0, 1.0);
  requireRange("particles.global_birth_max_speed_mps", particles.global_birth_max_speed_mps, 0.0,
               particles.max_speed_mps, true);
  requireRange("prediction.reference_dt_s", prediction.reference_dt_s, 0.0, 100.0, true);
  requireRange("prediction.free_to_unknown", prediction.free_to_unknown, 0.0, 1.0);
  requireRange("prediction.static_to_unknown", prediction.static_to_unknown, 0.0, 1.0);
  requireRange("prediction.dynamic_to_unknown", prediction.dynamic_to_unknown, 0.0, 1.0);
  requireRange("time.max_gap_s", time.max_gap_s, 0.0, 1e6, true);
  if (time.max_detections < 1) fail("time.max_detections", "must be at least 1");
  requireRange("time.min_state_probability", time.min_state_probability, 0.0, 0.01);
  if (compute.threads < 1 || compute.threads > 2) fail("compute.threads", "must be 1 or 2");
  requireRange("output.grid_rate_hz", output.grid_rate_hz, 0.0, 1000.0);
  requireRange("output.occupancy_rate_hz", output.occupancy_rate_hz, 0.0, 1000.0);
}

}  // namespace rdogm::dogm
