// Cell state computation (III-B-2, eqs. 5-12) and the Bayesian update of the grid with the
// resulting measurement grid.
//
// Representation: a four-vector [unknown, free, static, dynamic] summing to 1. In the measurement
// grid the unknown entry is the part of the cell the scan says nothing about (ignorance), exactly
// as the unknown state of the grid. The update combines grid and measurement conjunctively on the
// frame {free, static, dynamic}, unknown being the whole frame (for evidence on single states this
// is the product rule of Bayes with the unknown parts acting as a vacuous likelihood / prior); the
// conflicting part becomes unknown (Yager's rule). See docs/algorithm.md.
#pragma once

#include <array>
#include <cstddef>
#include <vector>

#include "rdogm/dogm/cell_grid.hpp"
#include "rdogm/dogm/detections.hpp"
#include "rdogm/dogm/measurement_grid.hpp"
#include "rdogm/dogm/params.hpp"

namespace rdogm::dogm {

using State4 = std::array<double, 4>;  ///< [unknown, free, static, dynamic]

class CellStateModel {
 public:
  explicit CellStateModel(const StateParams& p) : p_(p) {}

  /// Eq. 6.
  double fd(double d_m) const;
  /// Eq. 7: P_free = 1 - f_d(d_c) (also P_meas(unk) for C_unk cells).
  double pFree(double d_m) const { return 1.0 - fd(d_m); }
  /// P(v_r != 0) = Phi((|v_r| - threshold) / sigma), sigma = max(range-rate noise, floor).
  double pMoving(double vr_mps, double vr_std_mps) const;
  /// Eqs. 8-9 with the cell's prior: returns {P_static, P_dyn}.
  static std::array<double, 2> occupiedSplit(double f_d, double p_moving, double prior_static,
                                             double prior_dyn);
  /// Eqs. 10-11: min-max normalisation over one scan. All equal (or a single detection): 1.
  static void normaliseRcs(const float* rcs, std::size_t n, float* rcs_norm);
  /// Eq. 12 literally: rcs' * P + (1 - rcs') * [0.5 0.5 0.5 0.5].
  static State4 blendRcs(const State4& p, double rcs_norm);
  /// The eq. 12 vector as measurement masses: the 0.5 vector is the paper's no-information element,
  /// so with r = 2 - sum(Q) the evidence on a state is Q_k - (1 - r)/2 and the rest is unknown.
  /// For r = 1 this is the identity, for r = 0 it gives [1 0 0 0] (no information).
  static State4 toMass(const State4& q);

  /// The paper's vector P (before eq. 12) of one measured cell.
  /// C_free: [f_d, 1 - f_d, 0, 0] (eq. 7; the rest is not known).
  /// C_occ:  [1 - P_s - P_d, 0, P_s, P_d] (eqs. 8-9).
  /// C_unk:  [1 - f_d, 0, f_d P(v_r = 0), f_d P(v_r != 0)] (P_unk like eq. 7; the residual near the
  ///         detection is occupancy behind its front face, split by the range rate).
  State4 cellVector(MeasClass cls, double d_m, double p_moving, const State4& prior) const;

  /// Eqs. 5-12 for every cell of the measurement grid (masses written into meas.m_*), by the
  /// code DogmFilter::stateStep runs (block::gather and block::masses over blocks of cells).
  void compute(MeasurementGrid& meas, const DetectionSet& dets, const CellGrid& grid,
               double vr_std_mps);
  /// The per-scan part of compute(): P(v_r != 0) of every detection (detPMoving()). DogmFilter
  /// calls it and then runs the per-cell part fused with the other state steps.
  void prepare(const DetectionSet& dets, double vr_std_mps);
  const float* detPMoving() const { return det_p_moving_.data(); }

  const StateParams& params() const { return p_; }

 private:
  StateParams p_;
  std::vector<float> det_p_moving_;  // P(v_r != 0) per detection of the scan
};

/// Conjunctive combination of [U, F, S, D] vectors (U = ignorance), conflict to U (Yager), then
/// every state floored at min_p and the result renormalised.
/// conflict_to_unknown in [0, 1]: the share of the conflicting mass given to unknown (1: Yager's
/// rule), the rest renormalised away (0: Dempster's rule). free_to_dynamic in [0, 1]: the share of
/// the conflict between the prior's free and the measurement's dynamic mass given to dynamic first.
State4 combine(const State4& prior, const State4& meas, double min_p,
               double conflict_to_unknown = 1.0, double free_to_dynamic = 0.0);

/// Applies combine() to every cell of the measurement grid, by the code DogmFilter::stateStep
/// runs (block::combine over blocks of cells).
void updateGrid(const MeasurementGrid& meas, CellGrid& grid, double min_p,
                double conflict_to_unknown = 1.0, double free_to_dynamic = 0.0);

}  // namespace rdogm::dogm
