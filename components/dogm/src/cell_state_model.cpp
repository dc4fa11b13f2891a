#include "rdogm/dogm/cell_state_model.hpp"

#include <algorithm>
#include <cmath>

#include "clones.hpp"
#include "rdogm/dogm/probability.hpp"

namespace rdogm::dogm {

double CellStateModel::fd(double d_m) const {
  if (!std::isfinite(d_m)) return 0.0;
  return distancePdf(d_m, p_.sigma_d_m);  // eq. 6
}

double CellStateModel::pMoving(double vr_mps, double vr_std_mps) const {
  const double sigma = std::max(vr_std_mps, p_.vr_noise_floor_mps);
  return probMoving(vr_mps, p_.vr_threshold_mps, sigma);
}

std::array<double, 2> CellStateModel::occupiedSplit(double f_d, double p_moving,
                                                    double prior_static, double prior_dyn) {
  const double p_dyn = f_d * p_moving + (1.0 - f_d) * prior_dyn;                // eq. 8
  const double p_static = f_d * (1.0 - p_moving) + (1.0 - f_d) * prior_static;  // eq. 9
  return {p_static, p_dyn};
}

void CellStateModel::normaliseRcs(const float* rcs, std::size_t n, float* rcs_norm) {
  if (n == 0) return;
  float lo = rcs[0], hi = rcs[0];  // eq. 10
  for (std::size_t i = 1; i < n; ++i) {
    lo = std::min(lo, rcs[i]);
    hi = std::max(hi, rcs[i]);
  }
  const float span = hi - lo;
  if (!(span > 0.0f)) {  // all equal: no ranking possible, every detection counts fully
    std::fill(rcs_norm, rcs_norm + n, 1.0f);
    return;
  }
  for (std::size_t i = 0; i < n; ++i) rcs_norm[i] = (rcs[i] - lo) / span;  // eq. 11
}

State4 CellStateModel::blendRcs(const State4& p, double r) {
  State4 q;
  for (int k = 0; k < 4; ++k) q[k] = r * p[k] + (1.0 - r) * 0.5;  // eq. 12
  return q;
}

State4 CellStateModel::toMass(const State4& q) {
  const double r = 2.0 - (q[0] + q[1] + q[2] + q[3]);
  const double off = 0.5 * (1.0 - r);
  State4 m;
  m[kF] = std::max(0.0, q[kF] - off);
  m[kS] = std::max(0.0, q[kS] - off);
  m[kD] = std::max(0.0, q[kD] - off);
  m[kU] = std::max(0.0, 1.0 - m[kF] - m[kS] - m[kD]);
  return m;
}

State4 CellStateModel::cellVector(MeasClass cls, double d_m, double p_moving,
                                  const State4& prior) const {
  const double f = fd(d_m);  // eqs. 5-6
  switch (cls) {
    case MeasClass::kFree: {
      const double pf = 1.0 - f;  // eq. 7
      return {1.0 - pf, pf, 0.0, 0.0};
    }
    case MeasClass::kOccupied: {
      const auto sd = occupiedSplit(f, p_moving, prior[kS], prior[kD]);  // eqs. 8-9
      return {std::max(0.0, 1.0 - sd[0] - sd[1]), 0.0, sd[0], sd[1]};
    }
    case MeasClass::kUnknown:
    default: {
      const double pu = 1.0 - f;  // like eq. 7, for C_unk
      return {pu, 0.0, f * (1.0 - p_moving), f * p_moving};
    }
  }
}

// flatten: cellVector / blendRcs / toMass inlined into the cell loop (same arithmetic).
RDOGM_CLONES [[gnu::flatten]] void CellStateModel::compute(MeasurementGrid& meas,
                                                           const DetectionSet& dets,
                                                           const CellGrid& grid,
                                                           double vr_std_mps) {
  det_p_moving_.resize(dets.size());
  for (std::size_t i = 0; i < dets.size(); ++i) {
    det_p_moving_[i] = static_cast<float>(pMoving(dets.vr_mps[i], vr_std_mps));
  }
  const std::size_t n = meas.size();
  for (std::size_t k = 0; k < n; ++k) {
    const int c = meas.cell[k];
    const int det = meas.det[k];
    double p_moving = 0.0;
    double rcs_n = 1.0;  // cells without an associated detection are not weighted
    if (det >= 0) {
      p_moving = det_p_moving_[det];
      if (p_.rcs_weighting) rcs_n = dets.rcs_norm[det];
    }
    const State4 prior = {grid.p_unknown[c], grid.p_free[c], grid.p_static[c], grid.p_dynamic[c]};
    const State4 pv = cellVector(meas.cls[k], meas.dist_m[k], p_moving, prior);
    State4 m = toMass(blendRcs(pv, rcs_n));  // eq. 12
    // A radar misses targets (p_detect < 1): free evidence of one scan is bounded, and implicit
    // free space (a sector without any return) carries the ISM's weight for it.
    if (m[kF] > 0.0) {
      const double f = m[kF] * p_.free_mass_max * meas.weight[k];
      m[kU] += m[kF] - f;
      m[kF] = f;
    }
    meas.m_u[k] = static_cast<float>(m[kU]);
    meas.m_f[k] = static_cast<float>(m[kF]);
    meas.m_s[k] = static_cast<float>(m[kS]);
    meas.m_d[k] = static_cast<float>(m[kD]);
  }
}

State4 combine(const State4& p, const State4& m, double min_p, double conflict_to_unknown) {
  // Conjunctive combination of evidence on single states; U is the whole frame (ignorance).
  State4 o;
  o[kF] = p[kF] * (m[kF] + m[kU]) + p[kU] * m[kF];
  o[kS] = p[kS] * (m[kS] + m[kU]) + p[kU] * m[kS];
  o[kD] = p[kD] * (m[kD] + m[kU]) + p[kU] * m[kD];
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

RDOGM_CLONES [[gnu::flatten]] void updateGrid(const MeasurementGrid& meas, CellGrid& grid,
                                              double min_p, double conflict_to_unknown) {
  const std::size_t n = meas.size();
  for (std::size_t k = 0; k < n; ++k) {
    const int c = meas.cell[k];
    const State4 prior = {grid.p_unknown[c], grid.p_free[c], grid.p_static[c], grid.p_dynamic[c]};
    const State4 m = {meas.m_u[k], meas.m_f[k], meas.m_s[k], meas.m_d[k]};
    const State4 o = combine(prior, m, min_p, conflict_to_unknown);
    grid.p_unknown[c] = static_cast<float>(o[kU]);
    grid.p_free[c] = static_cast<float>(o[kF]);
    grid.p_static[c] = static_cast<float>(o[kS]);
    grid.p_dynamic[c] = static_cast<float>(o[kD]);
  }
}

}  // namespace rdogm::dogm
