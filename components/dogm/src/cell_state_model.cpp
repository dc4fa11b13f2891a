#include "rdogm/dogm/cell_state_model.hpp"

#include <algorithm>
#include <cmath>

#include "cell_kernels.hpp"
#include "rdogm/dogm/probability.hpp"
#include "state_block.hpp"

namespace rdogm::dogm {

double CellStateModel::fd(double d_m) const { return kernel::fd(d_m, p_.sigma_d_m); }

double CellStateModel::pMoving(double vr_mps, double vr_std_mps) const {
  const double sigma = std::max(vr_std_mps, p_.vr_noise_floor_mps);
  return probMoving(vr_mps, p_.vr_threshold_mps, sigma);
}

std::array<double, 2> CellStateModel::occupiedSplit(double f_d, double p_moving,
                                                    double prior_static, double prior_dyn) {
  return kernel::occupiedSplit(f_d, p_moving, prior_static, prior_dyn);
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

State4 CellStateModel::blendRcs(const State4& p, double r) { return kernel::blendRcs(p, r); }

State4 CellStateModel::toMass(const State4& q) { return kernel::toMass(q); }

State4 CellStateModel::cellVector(MeasClass cls, double d_m, double p_moving,
                                  const State4& prior) const {
  return kernel::cellVector(p_.sigma_d_m, cls, d_m, p_moving, prior);
}

void CellStateModel::prepare(const DetectionSet& dets, double vr_std_mps) {
  det_p_moving_.resize(dets.size());
  for (std::size_t i = 0; i < dets.size(); ++i) {
    det_p_moving_[i] = static_cast<float>(pMoving(dets.vr_mps[i], vr_std_mps));
  }
}

// The per-cell part runs exactly as in DogmFilter::stateStep: blocks of measured cells through
// block::gather and block::masses (four cells at a time where the CPU has AVX2).
void CellStateModel::compute(MeasurementGrid& meas, const DetectionSet& dets, const CellGrid& grid,
                             double vr_std_mps) {
  prepare(dets, vr_std_mps);
  block::Scratch s;
  const std::size_t n = meas.size();
  for (std::size_t k0 = 0; k0 < n; k0 += block::kSize) {
    const int nb = static_cast<int>(std::min<std::size_t>(block::kSize, n - k0));
    block::gather(p_, meas, k0, nb, det_p_moving_.data(), dets, grid, s);
    block::masses(p_, meas, k0, nb, s);
  }
}

State4 combine(const State4& p, const State4& m, double min_p, double conflict_to_unknown,
               double free_to_dynamic) {
  return kernel::combine(p, m, min_p, conflict_to_unknown, free_to_dynamic);
}

// As the grid update of DogmFilter::stateStep: block::combine over blocks of measured cells.
void updateGrid(const MeasurementGrid& meas, CellGrid& grid, double min_p,
                double conflict_to_unknown, double free_to_dynamic) {
  block::Scratch s;
  const std::size_t n = meas.size();
  for (std::size_t k0 = 0; k0 < n; k0 += block::kSize) {
    const int nb = static_cast<int>(std::min<std::size_t>(block::kSize, n - k0));
    for (int i = 0; i < nb; ++i) {
      const std::int32_t c = meas.cell[k0 + static_cast<std::size_t>(i)];
      s.pu[i] = grid.p_unknown[c];
      s.pf[i] = grid.p_free[c];
      s.ps[i] = grid.p_static[c];
      s.pd[i] = grid.p_dynamic[c];
    }
    block::combine(meas, k0, nb, s, min_p, conflict_to_unknown, free_to_dynamic);
    for (int i = 0; i < nb; ++i) {
      const std::int32_t c = meas.cell[k0 + static_cast<std::size_t>(i)];
      grid.p_unknown[c] = s.pu[i];
      grid.p_free[c] = s.pf[i];
      grid.p_static[c] = s.ps[i];
      grid.p_dynamic[c] = s.pd[i];
    }
  }
}

}  // namespace rdogm::dogm
