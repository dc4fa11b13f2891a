// Parameters of the DOGM core. One home for every value: config/dogm.yaml. The defaults below are
// that file's values (tests/common/config_test.cpp fails when the two differ), so code that starts
// from defaults() runs the filter dogm_node runs. SI units (metres, seconds, m/s, radians).
#pragma once

#include <cstdint>
#include <stdexcept>
#include <string>
#include <vector>

#include "rdogm/common/config_error.hpp"

namespace YAML {
class Node;
}

namespace rdogm::dogm {

/// Refused configuration; what() names the file, the key and the problem.
using ConfigError = rdogm::ConfigError;

/// Preset of the paper's two variants (Section IV-A): the radar-centric DOGM and the baseline.
enum class Mode { kRadarCentric, kHsbofRs };

/// Inverse sensor model used to determine the measurement cells (III-B-1).
enum class IsmType { kRadarFov, kRayCast };

/// Which cells are dynamic for the births of III-B-4 (and for "newly" dynamic).
enum class BirthDecision {
  kArgmax,     ///< dynamic is the most probable of the four states, unknown included
  kPignistic,  ///< dynamic holds more mass than free and than static: the most probable state once
               ///< the unknown mass is spread evenly over the three (pignistic transform)
};

/// Who gets particles and how they are resampled (III-B-4 against HSBOF [4]).
enum class ParticleScheme {
  kDynamicCells,  ///< birth_per_cell particles in each newly dynamic (arg-max) cell; per-cell
                  ///< resampling
  kGlobalBudget,  ///< one particle budget; births in proportion to new dynamic mass; global
                  ///< resampling
};

const char* modeName(Mode m);
const char* ismName(IsmType t);
const char* particleSchemeName(ParticleScheme s);

struct GridParams {
  double size_m = 100.0;      ///< side length of the square ego-centred grid
  double resolution_m = 0.2;  ///< cell side (paper IV-A)
  int recentre_cells = 1;     ///< shift the grid once the ego is this many cells off-centre
  /// |x| or |y| of the ego's world position above this: the scan is skipped (kSkippedInvalid).
  double max_ego_coordinate_m = 1.0e8;
};

struct IsmParams {
  IsmType type = IsmType::kRadarFov;
  double angular_bin_rad = 0.00872664626;  ///< width of one angular sector of the FOV ISM (0.5 deg)
  double angular_sigma_factor = 2.0;       ///< occupied footprint: +- k * azimuth_std
  double range_sigma_factor = 2.0;         ///< occupied footprint: +- k * range_std
  double implicit_free_max_range_m = 30.0;  ///< cap for implicit free space without a detection
  double distance_gate_m = 3.0;             ///< f_d(d) taken as 0 beyond it (C_free, C_unk cells)
  double implicit_free_weight =
      1.0;  ///< evidence weight of implicit free space (no return in the sector)
  /// Ray-cast ISM (the baseline's lidar-style evidence): occupancy evidence of every cell of a
  /// detection's range / azimuth footprint (stands for f_d in eqs. 8-9)...
  double ray_cast_p_occ = 0.8;
  /// ... and free evidence of the cells on the ray in front of it (stands for 1 - f_d in eq. 7).
  double ray_cast_p_free = 0.35;
};

struct StateParams {
  double sigma_d_m = 1.0;           ///< eq. 6
  double vr_threshold_mps = 0.5;    ///< |v_r| above it means moving (Fig. 4)
  double vr_noise_floor_mps = 0.1;  ///< lower bound of the range-rate noise in P(v_r != 0)
  bool rcs_weighting = true;        ///< eqs. 10-12
  /// A scan of a radar slower than this (measured rate f) counts as reference / f scans of the same
  /// evidence: each measured cell's unknown mass U becomes U^(reference / f), the others grow in
  /// proportion. Radars at this rate or faster are unchanged; 0 = off.
  double evidence_reference_rate_hz = 12.0;
  double conflict_to_unknown =
      1.0;                     ///< grid update: share of conflict to unknown (1 Yager, 0 Dempster)
  double free_mass_max = 1.0;  ///< free evidence of one scan is at most this (radars miss targets)
  /// Grid update: the share of the conflict between a free prior and dynamic evidence (a moving
  /// detection where the cell was free: something moved in) given to dynamic instead of unknown.
  double free_to_dynamic = 1.0;
  /// A cell measured occupied takes no free evidence from any scan for this long afterwards (a
  /// radar that misses an object is no evidence against another that saw it); 0 = off.
  double occupied_hold_s = 0.2;
};

struct CorrectionParams {
  bool enabled = true;  ///< eq. 14
  double s_l = 0.5;     ///< eq. 14
  double d_l = 0.5;     ///< eq. 14
  double velocity_threshold_mps =
      0.5;                          ///< P(v != 0) of a cell: threshold on the mean particle speed
  double velocity_sigma_mps = 0.5;  ///< ... and its softness
  /// The cell's particles correct it only when their mean velocity, seen along the line of sight
  /// of the cell's detection, is within this of its range rate; 0 = always (eq. 14 as printed).
  double range_rate_gate_mps = 0.5;
};

struct DynabloxParams {
  bool enabled = true;               ///< false static detection (Radar-Dynablox)
  /// T_static in seconds; per scan it becomes an observation count at the measured scan rate of its
  /// radar (FalseStaticDetector::setScanRate).
  double t_static_s = 0.2;
  /// T_free in observations of the cell: the wall-edge flicker it rejects alternates per scan
  /// (about 5 free, 5 static), whatever the scan rate (docs/algorithm.md 9).
  int t_free_observations = 12;
  double free_confidence = 0.95;     ///< P(free) that counts as high-confidence free space
  double birth_max_speed_mps = 2.0;  ///< speed bound of particles born in converted cells
  /// Dynablox's "ever-free" rule [28]: a cell static this long (observations at the scan rate; not
  /// converted) clears the free history of the cells within neighbour_radius_cells, so structure
  /// that has been there all along cannot reveal its own edge as "appeared in free space".
  /// 0 = off (the paper's rule as printed).
  double neighbour_static_s = 0.5;
  int neighbour_radius_cells = 5;  ///< Chebyshev radius of that neighbourhood
  /// A free history at least this long survives that rule: space observed free that long is road,
  /// not the flickering edge of a structure (0 = every history is cleared).
  double neighbour_keeps_free_s = 0.0;
  /// Whether a cell whose convertible free history (longer than T_free) that rule cleared clears
  /// its own neighbours in turn once static long enough. false: only cells that never had such a
  /// history spread the rule, so it cannot follow a slow walker along its path.
  bool neighbour_rule_chains = false;
  /// Whether a dynamic cycle (not latched) keeps the free history like an unknown one. false: it
  /// clears it.
  bool dynamic_keeps_free_history = true;
  /// Whether implicit free space (a sector without any return, Prophet [22]) counts as
  /// high-confidence free history. false: only free space in front of a return does; a radar that
  /// missed a target says nothing about whether the target was there before.
  bool implicit_free_counts = false;
  /// Implicit free space counts as free history while the ego is slower than this (m/s; 0 = never):
  /// a standing radar keeps one view of a cell, so a target it misses stays missed.
  double implicit_free_counts_below_mps = 0.5;
};

struct ParticleParams {
  std::uint32_t max_particles = 200000;  ///< hard cap of the particle pool
  int birth_per_cell = 8;                ///< particles created per newly dynamic cell
  BirthDecision birth_decision = BirthDecision::kArgmax;  ///< which cells count as dynamic
  double birth_max_distance_m = 0.5;     ///< only cells this close to their detection get births
  int max_per_cell = 32;                 ///< resampling keeps at most this many per cell
  double min_cell_dynamic = 0.05;        ///< cells with less P(dyn) lose their particles
  double max_speed_mps = 30.0;           ///< bound of sampled velocities [29]
  bool range_rate_sampling = true;       ///< radial velocity from the nearest range rate
  double range_rate_sigma_mps = 0.5;     ///< f_r of eq. 16 and radial birth spread
  /// Share of births whose tangential velocity comes from a fit of the range rates around the
  /// cell's detection (one rigid velocity through the scan's neighbouring range rates); the rest
  /// draw it from the uniform prior. 0 = off (docs/algorithm.md).
  double birth_fit_share = 0.75;
  double birth_fit_radius_m = 2.0;       ///< detections of the fit: this close to the cell's one
  /// Births without a fit draw their tangential speed uniformly within +-this (and |v| <= the speed
  /// bound); 0 = up to the speed bound.
  double birth_tangential_max_mps = 12.0;
  double birth_fit_max_sigma_mps = 5.0;  ///< fit used only when its tangential 1-sigma is below
  double epsilon = 0.01;                 ///< eq. 16
  double weight_gate_m = 3.0;            ///< eq. 16 applies when a detection is this close
  double position_noise_m_per_sqrt_s = 0.1;    ///< prediction process noise
  double velocity_noise_mps_per_sqrt_s = 1.0;  ///< prediction process noise
  ParticleScheme scheme = ParticleScheme::kDynamicCells;
  /// kGlobalBudget (HSBOF [4]): particles after each resampling (the whole set)...
  std::uint32_t global_budget = 1500;
  /// ... of which this share is drawn anew in each update, in proportion to new dynamic mass.
  double global_birth_share = 0.1;
  /// ... and p_B: share of a cell's updated dynamic mass given to new particles where particles
  /// predicted into it already (Nuss et al. [7]); all of it where none did.
  double global_birth_probability = 0.02;
  /// ... and the bound of the births' uniform velocity prior (a disc of this radius).
  double global_birth_max_speed_mps = 30.0;
};

struct PredictionParams {
  double reference_dt_s = 0.1;       ///< time step the entries of eq. 17 refer to
  double free_to_unknown = 0.1;      ///< eq. 17, row 1 column 2
  double static_to_unknown = 0.1;    ///< eq. 17, row 1 column 3
  double dynamic_to_unknown = 0.05;  ///< eq. 17, row 1 column 4
  /// Eq. 17 in a cell with particles: the static -> dynamic entry P(v != 0) is weighed by the
  /// particles' share D / (D + S) of the cell's occupied mass (a few stray particles do not turn a
  /// static cell dynamic); false = P(v != 0) of the mean velocity alone. Preset by the mode
  /// (radar-centric true, HSBOF-RS false), YAML `modifications.eq17_particle_share`.
  bool moving_share_of_occupancy = true;
};

struct TimeParams {
  double max_gap_s = 1.0;                ///< a larger forward jump resets the filter
  std::uint32_t max_detections = 20000;  ///< larger scans are decimated deterministically
  double min_state_probability =
      1e-4;  ///< no state of a cell drops below this (keeps it responsive)
};

/// How the filter uses the CPU (results do not depend on it).
struct ComputeParams {
  /// 1: everything on the calling thread. 2: the prediction of a scan (eq. 17, grid shift,
  /// particle motion) runs on a second thread while the calling thread computes the detections
  /// and the inverse sensor model; the same results bit for bit.
  int threads = 1;
};

/// Which scans' objects dogm_node publishes.
enum class ObjectsCadence { kWithGrid, kEveryScan };
const char* objectsCadenceName(ObjectsCadence c);

/// dogm_node's publication cadence, in scan time (the scans' timestamps, so a replay faster than
/// real time publishes the same states). The filter runs every step for every scan whatever these
/// say; dogm_eval scores every scan.
struct OutputParams {
  /// rt/dogm/grid at most this often; 0 = after every update (rdogm::dogm::OutputSchedule).
  double grid_rate_hz = 20.0;
  /// kWithGrid: the objects (and markers) of each published grid only; kEveryScan: of every scan.
  ObjectsCadence objects = ObjectsCadence::kWithGrid;
  /// rt/dogm/occupancy at most this often, from published grids; 0 = with every published grid.
  double occupancy_rate_hz = 2.0;
};

/// Multipath ghosts: a moving detection (|v_r| >= state.vr_threshold_mps) whose line of sight
/// crosses a cell the grid holds static with P(static) >= static_p_min, more than margin_m before
/// the detection, lies behind a reflecting surface: it is taken as a mirror image of a mover in
/// front of it (the path sensor -> surface -> object) and not used. With partner_radius_m > 0 it
/// is so taken only when its mirror image across that surface (the line through the static cells
/// within surface_radius_m of the crossing, by their principal axis) lies within partner_radius_m
/// of a moving detection of the same scan or of a cell with P(dynamic) >= partner_p_dynamic, on
/// the sensor's side of the surface: the object the ghost mirrors. The grid read is the state
/// before the scan's prediction. static_p_min 0 = off.
struct MultipathParams {
  double static_p_min = 0.0;
  double margin_m = 1.0;
  double surface_radius_m = 1.0;
  double partner_radius_m = 3.0;
  double partner_p_dynamic = 0.5;
  /// Angle between the line of sight and the surface below which the surface is no mirror.
  double min_grazing_angle_rad = 0.6108652;
};

struct DogmParams {
  Mode mode = Mode::kRadarCentric;
  GridParams grid;
  IsmParams ism;
  StateParams state;
  CorrectionParams correction;
  MultipathParams multipath;
  DynabloxParams dynablox;
  ParticleParams particles;
  PredictionParams prediction;
  TimeParams time;
  ComputeParams compute;
  OutputParams output;

  /// The shipped values (config/dogm.yaml), radar-centric mode.
  static DogmParams defaults();
  /// Sets the per-modification switches to the preset of `m` (mode itself too).
  void applyMode(Mode m);
  /// Names of the `modifications:` switches whose value differs from the preset of `mode` (an
  /// ablation in the config), e.g. {"measurement_correction"}. applyMode() would undo them.
  std::vector<std::string> modificationsOffPreset() const;
  /// The warning a tool prints when its --mode `cli_mode` is about to applyMode() over such an
  /// ablation (naming the switches it resets); empty when there is none.
  std::string modeResetWarning(const std::string& tool, const std::string& cli_mode) const;
  /// Reads config/dogm.yaml (or another file of its layout); absent keys keep the defaults().
  /// With `log`, every key read is recorded with the value in effect (tests/common).
  static DogmParams fromYamlFile(const std::string& path, config::KeyLog* log = nullptr);
  static DogmParams fromYaml(const YAML::Node& root);
  static DogmParams fromYaml(const YAML::Node& root, const config::Source& source);
  void validate() const;

  int gridCells() const;  ///< cells along one side
};

}  // namespace rdogm::dogm
