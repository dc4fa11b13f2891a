// State correction (III-B-3): the measurement grid correction of eq. 14 and Radar-Dynablox false
// static detection.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rdogm/dogm/cell_grid.hpp"
#include "rdogm/dogm/measurement_grid.hpp"
#include "rdogm/dogm/params.hpp"
#include "rdogm/dogm/particle_set.hpp"

namespace rdogm::dogm {

/// Measurement grid correction, eq. 14: a cell that moves fast in the current DOGM cannot abruptly
/// become static. P(v != 0) comes from the weighted mean velocity of the cell's particles; a cell
/// without particles carries no velocity information and is left unchanged.
class StateCorrection {
 public:
  explicit StateCorrection(const CorrectionParams& p) : p_(p) {}
  /// P(v != 0) of a cell from its mean particle speed.
  double pMoving(double speed_mps) const;
  /// Eq. 14 on the static / dynamic entries of one measurement vector (eq. 13).
  static void correct(double s_l, double d_l, double p_moving, double p_still, double& m_static,
                      double& m_dyn);
  /// Applies eq. 14 to every measured cell that holds particles (per cell the correction
  /// DogmFilter::stateStep runs, kernel::correctCell). Without the scan's detections it cannot
  /// apply correction.range_rate_gate_mps: this is eq. 14 as printed (the gate is DogmFilter's).
  /// Returns the cells changed.
  std::size_t apply(MeasurementGrid& meas, const ParticleSet& particles) const;

 private:
  CorrectionParams p_;
};

/// Radar-Dynablox: a cell that turns static after being high-confidence free space must have moved
/// there, so it is dynamic. Counts observed cycles per cell (CellGrid history arrays).
class FalseStaticDetector {
 public:
  /// The times of DynabloxParams as observation counts at one scan rate.
  struct Counts {
    int t_static = 255;            ///< "static for more than T_static cycles" (255: never)
    int t_free = 255;              ///< "previously free for more than T_free cycles"
    int neighbour_static = 0;      ///< 0: the neighbour rule is off
    int neighbour_keeps_free = 0;  ///< 0: every free history is cleared
  };
  /// Counts at `rate_hz` (round(time x rate), T_static at least 1, a non-zero neighbour time
  /// at least 1, each at most 250; T_free is a count already). rate_hz <= 0 (unknown): T_static
  /// 255, nothing converts, the neighbour rule off.
  static Counts countsAt(const DynabloxParams& p, double rate_hz);

  explicit FalseStaticDetector(const DynabloxParams& p) : p_(p), n_(countsAt(p, 0.0)) {}
  /// The scan rate of the radar whose scan is observed next (0: not known yet).
  void setScanRate(double rate_hz) { n_ = countsAt(p_, rate_hz); }
  const Counts& counts() const { return n_; }
  /// One observed cycle of cell c after the grid update; `implicit_free`: the scan's evidence for
  /// the cell was implicit free space (no return in its sector). Returns true when the cell's
  /// static probability was turned into dynamic probability.
  bool observe(CellGrid& grid, int c, bool implicit_free = false) const;
  /// observe() (which DogmFilter::stateStep calls per observed cell) for every cell of the
  /// measurement grid; returns the number of converted cells and
  /// appends them to `converted` when given.
  std::size_t apply(const MeasurementGrid& meas, CellGrid& grid,
                    std::vector<std::int32_t>* converted = nullptr) const;

 private:
  /// free_run and free_before of every cell within neighbour_radius_cells of c set to 0.
  void clearNeighbourFreeHistory(CellGrid& g, int c) const;
  DynabloxParams p_;
  Counts n_;
};

}  // namespace rdogm::dogm
