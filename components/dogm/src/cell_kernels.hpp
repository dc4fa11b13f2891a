// Per-cell kernels of the state step (eqs. 5-14 and the grid update), one definition each. The
// components' whole-grid passes (CellStateModel::compute, StateCorrection::apply, updateGrid) loop
// over them, and DogmFilter runs them fused, all steps of one measured cell after another (one
// pass over the measurement grid instead of five; the same operations in the same order per cell,
// and the cells are independent, so the same results). Internal header: not installed.
#pragma once

#include <algorithm>
#include <array>
#include <cmath>
#include <cstddef>

#include "rdogm/dogm/cell_grid.hpp"
#include "rdogm/dogm/cell_state_model.hpp"
#include "rdogm/dogm/detections.hpp"
#include "rdogm/dogm/measurement_grid.hpp"
#include "rdogm/dogm/params.hpp"
#include "rdogm/dogm/particle_set.hpp"
#include "rdogm/dogm/probability.hpp"

namespace rdogm::dogm::kernel {

/// Eq. 6 (0 for a cell without a detection: infinite distance).
inline double fd(double d_m, double sigma_d_m) {
  if (!std::isfinite(d_m)) return 0.0;
  return distancePdf(d_m, sigma_d_m);
}

/// Eqs. 8-9: {P_static, P_dyn}.
inline std::array<double, 2> occupiedSplit(double f_d, double p_moving, double prior_static,
                                           double prior_dyn) {
  const double p_dyn = f_d * p_moving + (1.0 - f_d) * prior_dyn;                // eq. 8
  const double p_static = f_d * (1.0 - p_moving) + (1.0 - f_d) * prior_static;  // eq. 9
  return {p_static, p_dyn};
}

/// The paper's vector P of one measured cell (CellStateModel::cellVector documents it), from f_d.
inline State4 cellVectorF(double f, MeasClass cls, double p_moving, double prior_static,
                          double prior_dyn) {
  switch (cls) {
    case MeasClass::kFree: {
      const double pf = 1.0 - f;  // eq. 7
      return {1.0 - pf, pf, 0.0, 0.0};
    }
    case MeasClass::kOccupied: {
      const auto sd = occupiedSplit(f, p_moving, prior_static, prior_dyn);  // eqs. 8-9
      return {std::max(0.0, 1.0 - sd[0] - sd[1]), 0.0, sd[0], sd[1]};
    }
    case MeasClass::kUnknown:
    default: {
      const double pu = 1.0 - f;  // like eq. 7, for C_unk
      return {pu, 0.0, f * (1.0 - p_moving), f * p_moving};
    }
  }
}

/// The same from the distance (eqs. 5-6).
inline State4 cellVector(double sigma_d_m, MeasClass cls, double d_m, double p_moving,
                         const State4& prior) {
  return cellVectorF(fd(d_m, sigma_d_m), cls, p_moving, prior[kS], prior[kD]);
}

/// Eq. 12 literally: r * P + (1 - r) * [0.5 0.5 0.5 0.5].
inline State4 blendRcs(const State4& p, double r) {
  State4 q;
  for (int k = 0; k < 4; ++k) q[k] = r * p[k] + (1.0 - r) * 0.5;  // eq. 12
  return q;
}

/// The eq. 12 vector as measurement masses (CellStateModel::toMass documents it).
inline State4 toMass(const State4& q) {
  const double r = 2.0 - (q[0] + q[1] + q[2] + q[3]);
  const double off = 0.5 * (1.0 - r);
  State4 m;
  m[kF] = std::max(0.0, q[kF] - off);
  m[kS] = std::max(0.0, q[kS] - off);
  m[kD] = std::max(0.0, q[kD] - off);
  m[kU] = std::max(0.0, 1.0 - m[kF] - m[kS] - m[kD]);
  return m;
}

/// Eq. 12 and the free-evidence bound from f_d and the cell's inputs: masses [U, F, S, D].
inline void massesOf(double f, MeasClass cls, double p_moving, double rcs_n, double prior_static,
                     double prior_dyn, double weight, double free_mass_max, float out[4]) {
  const State4 pv = cellVectorF(f, cls, p_moving, prior_static, prior_dyn);
  State4 m = toMass(blendRcs(pv, rcs_n));  // eq. 12
  // A radar misses targets (p_detect < 1): free evidence of one scan is bounded, and implicit
  // free space (a sector without any return) carries the ISM's weight for it.
  if (m[kF] > 0.0) {
    const double fm = m[kF] * free_mass_max * weight;
    m[kU] += m[kF] - fm;
    m[kF] = fm;
  }
  for (int k = 0; k < 4; ++k) out[k] = static_cast<float>(m[k]);
}

/// Conjunctive combination (the public combine() documents it).
inline State4 combine(const State4& p, const State4& m, double min_p, double conflict_to_unknown,
                      double free_to_dynamic) {
  // Conjunctive combination of evidence on single states; U is the whole frame (ignorance).
  State4 o;
  o[kF] = p[kF] * (m[kF] + m[kU]) + p[kU] * m[kF];
  o[kS] = p[kS] * (m[kS] + m[kU]) + p[kU] * m[kS];
  // A moving detection in a cell that was free: something moved in. The share free_to_dynamic of
  // that conflict (free prior, dynamic measurement) is evidence of the transition, not ignorance.
  o[kD] = p[kD] * (m[kD] + m[kU]) + p[kU] * m[kD] + free_to_dynamic * p[kF] * m[kD];
  o[kU] = p[kU] * m[kU];
  // Conflict (e.g. a free cell measured occupied) becomes unknown (Yager's rule) instead of being
  // renormalised away: a cell that changes its state passes through "unknown" instead of the old
  // state absorbing the new evidence.
  const double kept = o[kU] + o[kF] + o[kS] + o[kD];
  const double conflict = 1.0 - kept;
  if (conflict > 0.0) {
    // The share conflict_to_unknown goes to unknown (Yager); the rest is renormalised away
    // (Dempster: spread over the agreeing masses in proportion). Total conflict: all unknown.
    const double to_u = kept > 1e-9 ? conflict_to_unknown * conflict : conflict;
    o[kU] += to_u;
    const double rest = conflict - to_u;
    if (rest > 0.0) {
      const double g = 1.0 + rest / kept;
      for (int k = 0; k < 4; ++k) o[k] = k == kU ? (o[k] - to_u) * g + to_u : o[k] * g;
    }
  }
  double s2 = 0.0;
  for (int k = 0; k < 4; ++k) {
    o[k] = o[k] < min_p ? min_p : o[k];
    s2 += o[k];
  }
  const double inv = 1.0 / s2;
  for (int k = 0; k < 4; ++k) o[k] *= inv;
  return o;
}

/// Eq. 14 on the static / dynamic entries of one measurement vector (eq. 13).
inline void correct(double s_l, double d_l, double p_moving, double p_still, double& m_static,
                    double& m_dyn) {
  const double s = m_static, d = m_dyn;
  m_static = (1.0 - s_l * p_moving) * s + d_l * p_still * d;  // eq. 14, row 3
  m_dyn = s_l * p_moving * s + (1.0 - d_l * p_still) * d;     // eq. 14, row 4
}

/// Eq. 14 for entry k when its cell holds particles; true when the entry was changed.
inline bool correctCell(const CorrectionParams& p, MeasurementGrid& meas, std::size_t k,
                        const ParticleSet& particles, const DetectionSet* dets = nullptr,
                        double sensor_x_m = 0.0, double sensor_y_m = 0.0) {
  if (meas.m_s[k] <= 0.0f && meas.m_d[k] <= 0.0f) return false;
  double vx = 0.0, vy = 0.0;
  if (particles.cellCount(meas.cell[k]) == 0) return false;  // no velocity information
  if (!particles.cellMeanVelocity(meas.cell[k], vx, vy)) return false;
  const int j = meas.det[k];
  if (p.range_rate_gate_mps > 0.0 && dets != nullptr && j >= 0) {
    // The particles' mean velocity must explain the cell's own range rate: seen along the line
    // of sight it differs from it by at most the gate, else it is no evidence about this cell.
    const std::size_t jj = static_cast<std::size_t>(j);
    const double lx = dets->x_m[jj] - sensor_x_m, ly = dets->y_m[jj] - sensor_y_m;
    const double ln = fastHypot(lx, ly);
    if (ln > 0.0 &&
        std::fabs((vx * lx + vy * ly) / ln - dets->vr_mps[jj]) > p.range_rate_gate_mps) {
      return false;
    }
  }
  const double pm = probMoving(fastHypot(vx, vy), p.velocity_threshold_mps, p.velocity_sigma_mps);
  double s = meas.m_s[k], d = meas.m_d[k];
  correct(p.s_l, p.d_l, pm, 1.0 - pm, s, d);
  meas.m_s[k] = static_cast<float>(s);
  meas.m_d[k] = static_cast<float>(d);
  return true;
}

}  // namespace rdogm::dogm::kernel
