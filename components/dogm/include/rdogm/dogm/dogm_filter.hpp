// The radar-centric dynamic occupancy grid map (Section III), one update per radar scan.
// Pure core: no middleware. SI units; grid and particles in the world frame.
#pragma once

#include <cstdint>
#include <memory>
#include <string>

#include "rdogm/common/types.hpp"
#include "rdogm/dogm/cell_grid.hpp"
#include "rdogm/dogm/cell_state_model.hpp"
#include "rdogm/dogm/detections.hpp"
#include "rdogm/dogm/grid_geometry.hpp"
#include "rdogm/dogm/ism.hpp"
#include "rdogm/dogm/measurement_grid.hpp"
#include "rdogm/dogm/params.hpp"
#include "rdogm/dogm/particle_set.hpp"
#include "rdogm/dogm/prediction.hpp"
#include "rdogm/dogm/rng.hpp"
#include "rdogm/dogm/state_correction.hpp"

namespace rdogm::dogm {

namespace block {
struct Scratch;
}

enum class UpdateStatus {
  kOk,                    ///< scan used
  kEmptyScan,             ///< no usable detection: prediction and implicit free space only
  kResetTimeJump,         ///< gap above time.max_gap_s: filter reset, then the scan was used
  kSkippedTimeBackwards,  ///< timestamp before the last one: nothing changed
  kSkippedInvalid,        ///< ego pose or sensor mounting not usable: nothing changed
};
const char* statusName(UpdateStatus s);

/// Wall time of the steps of one update, milliseconds.
struct StepTimes {
  double predict_ms = 0.0;  ///< eq. 17, particle motion, grid shift, re-bucketing
  /// Detections to world, RCS, inverse sensor model (eqs. 1-4, 10-11). With compute.threads 2
  /// the prediction runs at the same time on the second thread; this then includes waiting for it.
  double ism_ms = 0.0;
  double state_ms = 0.0;      ///< eqs. 5-12, correction eq. 14, update, Dynablox
  double particles_ms = 0.0;  ///< eq. 16, births, normalisation and resampling
  double total_ms = 0.0;
};

struct UpdateResult {
  UpdateStatus status = UpdateStatus::kOk;
  std::string message;  ///< empty when kOk
  std::size_t detections_used = 0;
  std::size_t detections_rejected = 0;   ///< non-finite values
  std::size_t detections_decimated = 0;  ///< dropped to respect time.max_detections
  std::size_t detections_multipath = 0;  ///< moving ones behind a static surface (multipath.*)
  double dt_s = 0.0;                     ///< time since the previous used scan
  std::size_t measured_cells = 0;        ///< |C_meas|
  std::size_t corrected_cells = 0;       ///< eq. 14 applied
  std::size_t held_cells = 0;            ///< free evidence withheld (state.occupied_hold_s)
  std::size_t false_static_cells = 0;    ///< converted by Radar-Dynablox
  double scan_rate_hz = 0.0;  ///< the radar's mean scan rate since the last reset (0: first scan)
  std::size_t particles_born = 0;
  std::size_t births_refused = 0;  ///< particles not created because of max_particles
  std::size_t num_particles = 0;   ///< after the update
  StepTimes time;
};

class DogmFilter {
 public:
  explicit DogmFilter(const DogmParams& params, std::uint64_t seed = 1);
  ~DogmFilter();
  DogmFilter(const DogmFilter&) = delete;
  DogmFilter& operator=(const DogmFilter&) = delete;

  /// One scan of one sensor at its own timestamp: predict to it, update with it. Never throws on
  /// bad data; the status says what happened.
  UpdateResult update(const RadarScanData& scan);
  /// Fills the shared flat snapshot (reuses the buffers of `out`).
  void snapshot(GridSnapshot& out) const;
  /// Back to the state after construction (same seed).
  void reset();

  // ---- read access (clustering / object extraction) ----
  const DogmParams& params() const { return p_; }
  /// Grid geometry: width, height, resolution, world origin of cell (0, 0), cell <-> world.
  const GridGeometry& geometry() const { return geom_; }
  /// Per-cell probabilities (SoA): cells().p_unknown[i], p_free, p_static, p_dynamic.
  const CellGrid& cells() const { return cells_; }
  /// Particles (SoA, world frame), sorted by cell: particles().cellBegin(c) .. cellEnd(c).
  const ParticleSet& particles() const { return particles_; }
  std::size_t numParticles() const { return particles_.size(); }
  /// The longest mean scan period (s) of the radars seen within time.max_gap_s, each measured since
  /// its first scan after the last reset; 0 before any radar's second scan. The mean, not the
  /// shortest interval of nominalRate(): dropped scans lengthen the gaps the object windows span.
  double longestScanPeriodS() const;
  std::int64_t lastTimestampUs() const { return last_t_us_; }
  bool initialized() const { return initialized_; }
  /// The measurement grid of the last scan (for inspection and tests).
  const MeasurementGrid& lastMeasurement() const { return meas_; }

 private:
  void initAt(const EgoState& ego);
  /// Eq. 17, grid shift by (dcol, drow) (followEgo() computed it), particle motion, re-bucketing.
  void predict(double dt_s, int dcol, int drow);
  void followEgo(const EgoState& ego, int& dcol, int& drow);
  void prepareDetections(const RadarScanData& scan, const SensorPose& pose, UpdateResult& r);
  /// multipath.*: is the moving detection at world (xw, yw), seen along (rx, ry) of length
  /// `range` from the sensor, behind a static surface more than margin_m before it (and, with
  /// `partners`, the mirror image of a mover across one of the surfaces it is behind)?
  bool isMirrorGhost(const SensorPose& pose, double xw, double yw, double rx, double ry,
                     double range, bool partners) const;
  /// Whether a cell of these masses is dynamic for the births (particles.birth_decision).
  bool birthDynamic(float u, float f, float s, float d) const {
    return p_.particles.birth_decision == BirthDecision::kArgmax ? argmax4(u, f, s, d) == kD
                                                                 : d > f && d > s;
  }
  /// multipath.partner_radius_m: does the mirror image of (xw, yw) across the surface through the
  /// static cells around `cell` lie near a moving detection of the scan (mp_x_, mp_y_) or a
  /// dynamic cell, on the sensor's side of that surface?
  bool hasMirrorPartner(std::int32_t cell, double xw, double yw, double los_x, double los_y) const;
  void updateParticleWeights(const SensorPose& pose, double vr_std_mps);
  /// Steps 2-3 of a scan fused per measured cell (eqs. 5-14, the occupied hold, Radar-Dynablox).
  void stateStep(const SensorPose& pose, std::int64_t t_us, double vr_std_mps, double ego_speed_mps,
                 UpdateResult& r);
  void birthParticles(const SensorPose& pose, std::int64_t t_us, double vr_std_mps,
                      UpdateResult& r);
  /// Rigid-velocity fit of the range rates around detection j (birth_fit_*); false when the
  /// neighbourhood does not determine the tangential part well enough.
  bool fitVelocity(const SensorPose& pose, int j, double vr_std_mps);
  /// Velocity of a particle born at (x, y) for detection det (-1: none): radial part from its range
  /// rate with range-rate sampling (tangential from the fit when use_fit), else uniform; |v| <=
  /// vmax.
  void birthVelocity(const SensorPose& pose, double x, double y, int det, double vmax, bool use_fit,
                     double& vx, double& vy);
  /// particles: global_budget (HSBOF [4]): persistent weights, births from the budget in
  /// proportion to new dynamic mass, resampling over the whole set.
  void globalParticleStep(const SensorPose& pose, std::int64_t t_us, UpdateResult& r);

  DogmParams p_;
  std::uint64_t seed_;
  Rng rng_;
  GridGeometry geom_;
  double anchor_x_m_ = 0.0, anchor_y_m_ = 0.0;  ///< lattice of the origin
  long long offset_col_ = 0, offset_row_ = 0;   ///< origin = anchor + offset * resolution
  bool initialized_ = false;
  std::int64_t last_t_us_ = 0;
  int last_sensor_id_ = 0;
  EgoState last_ego_;

  CellGrid cells_;
  ParticleSet particles_;
  DetectionSet dets_;
  DetectionIndex det_index_;
  MeasurementGrid meas_;
  RadarFovIsm fov_ism_;
  RayCastIsm ray_ism_;
  CellStateModel state_model_;
  StateCorrection correction_;
  FalseStaticDetector dynablox_;
  /// Per radar (sensor id): its first and last scan time and its scans since the last reset; the
  /// mean scan rate turns Radar-Dynablox's times into observation counts.
  struct SensorClock {
    int id = 0;
    std::int64_t first_us = 0, last_us = 0;
    std::uint32_t scans = 0;
    std::int64_t min_dt_us = 0;  ///< shortest interval between two of its scans (0: fewer than 2)
  };
  std::vector<SensorClock> clocks_;
  /// Notes a scan of radar `id` at t_us; returns its mean scan rate (0 before its second scan, and
  /// after it was silent for longer than time.max_gap_s).
  double noteScan(int id, std::int64_t t_us);
  /// 1 / the shortest interval between two scans of radar `id` since its clock started: its rate
  /// with dropped scans not counted (0 before its third scan).
  double nominalRate(int id) const;
  OccupancyPrediction prediction_;
  /// compute.threads 2: the thread that runs predict() during the ISM.
  class PredictWorker;
  std::unique_ptr<PredictWorker> worker_;
  std::unique_ptr<block::Scratch> block_;  ///< per-block inputs of the state step

  // scratch (reused every cycle)
  std::vector<std::int32_t> prev_particle_cells_;
  std::vector<float> saved_state_;  ///< pre-prediction state of the cells with particles
  std::vector<std::uint8_t> touched_;
  std::vector<std::uint8_t> prev_dynamic_;  ///< per measured cell: birthDynamic() before the update
  /// state.evidence_reference_rate_hz / the scan's radar rate, at least 1 (stateStep).
  double evidence_power_ = 1.0;
  std::vector<float> prior_pd_;  ///< predicted P(dyn) of each measured cell before the update
  std::vector<std::int32_t> birth_cells_, birth_det_;  ///< global_budget: cells with new-born mass
  std::vector<float> birth_mass_;
  std::vector<std::uint32_t> decim_idx_;
  /// World positions of the scan's moving detections (multipath partners).
  std::vector<double> mp_x_, mp_y_;
  std::vector<std::int32_t> converted_;  ///< cells turned dynamic by Dynablox this scan
  std::vector<std::uint8_t> converted_flag_;
  // per detection of the scan: 0 not fitted yet, 1 fit usable, 2 not usable (birth_fit_share)
  std::vector<std::uint8_t> fit_state_;
  std::vector<float> fit_vx_, fit_vy_, fit_sigma_;
};

}  // namespace rdogm::dogm
