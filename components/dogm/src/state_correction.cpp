#include "rdogm/dogm/state_correction.hpp"

#include <algorithm>
#include <cmath>

#include "rdogm/dogm/probability.hpp"

namespace rdogm::dogm {

double StateCorrection::pMoving(double speed_mps) const {
  return probMoving(speed_mps, p_.velocity_threshold_mps, p_.velocity_sigma_mps);
}

void StateCorrection::correct(double s_l, double d_l, double p_moving, double p_still,
                              double& m_static, double& m_dyn) {
  const double s = m_static, d = m_dyn;
  m_static = (1.0 - s_l * p_moving) * s + d_l * p_still * d;  // eq. 14, row 3
  m_dyn = s_l * p_moving * s + (1.0 - d_l * p_still) * d;     // eq. 14, row 4
}

std::size_t StateCorrection::apply(MeasurementGrid& meas, const ParticleSet& particles) const {
  std::size_t changed = 0;
  const std::size_t n = meas.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (meas.m_s[k] <= 0.0f && meas.m_d[k] <= 0.0f) continue;
    double vx = 0.0, vy = 0.0;
    if (particles.cellCount(meas.cell[k]) == 0) continue;  // no velocity information (fast path)
    if (!particles.cellMeanVelocity(meas.cell[k], vx, vy)) continue;
    const double pm = pMoving(fastHypot(vx, vy));
    double s = meas.m_s[k], d = meas.m_d[k];
    correct(p_.s_l, p_.d_l, pm, 1.0 - pm, s, d);
    meas.m_s[k] = static_cast<float>(s);
    meas.m_d[k] = static_cast<float>(d);
    ++changed;
  }
  return changed;
}

bool FalseStaticDetector::observe(CellGrid& g, int c) const {
  const int cls = g.argmax(c);
  auto inc = [](std::uint8_t& v) {
    if (v < 255) ++v;
  };
  const int t_static = p_.t_static_cycles;
  // A converted cell stays latched (keeps being converted) until high-confidence free space shows
  // that the object has left.
  const bool latched = g.static_run[c] > t_static && g.free_before[c] > p_.t_free_cycles;
  if (cls == kF) {
    if (g.p_free[c] >= p_.free_confidence) {
      inc(g.free_run[c]);
      g.static_run[c] = 0;
    } else if (!latched) {
      g.static_run[c] = 0;  // transitional: breaks a static run, keeps the free history
    }
    return false;
  }
  if (cls == kS) {
    if (g.static_run[c] == 0) {
      g.free_before[c] = g.free_run[c];
      g.free_run[c] = 0;
    }
    inc(g.static_run[c]);
    // "static for more than T_static cycles and previously free for more than T_free cycles"
    if (g.static_run[c] > t_static && g.free_before[c] > p_.t_free_cycles) {
      g.p_dynamic[c] += g.p_static[c];
      g.p_static[c] = 0.0f;
      return true;
    }
    if (p_.neighbour_static_cycles > 0 && g.static_run[c] >= p_.neighbour_static_cycles) {
      clearNeighbourFreeHistory(g, c);
    }
    return false;
  }
  if (latched) {  // dynamic or unknown while the object stays
    inc(g.static_run[c]);
    return false;
  }
  g.static_run[c] = 0;
  if (cls == kD) g.free_run[c] = 0;
  return false;
}

void FalseStaticDetector::clearNeighbourFreeHistory(CellGrid& g, int c) const {
  // Dynablox [28] removes the "ever-free" label around voxels occupied for longer than its burn-in
  // time: the edge of a wall, a pole or a parked car flickers between free and static as the
  // footprint moves with the range noise, and would otherwise be converted again and again.
  const int w = g.width(), h = g.height();
  const int col = c % w, row = c / w, r = p_.neighbour_radius_cells;
  const int r0 = std::max(0, row - r), r1 = std::min(h - 1, row + r);
  const int c0 = std::max(0, col - r), c1 = std::min(w - 1, col + r);
  for (int y = r0; y <= r1; ++y) {
    std::uint8_t* fr = g.free_run.data() + static_cast<std::size_t>(y) * w;
    std::uint8_t* fb = g.free_before.data() + static_cast<std::size_t>(y) * w;
    for (int x = c0; x <= c1; ++x) {
      fr[x] = 0;
      fb[x] = 0;
    }
  }
}

std::size_t FalseStaticDetector::apply(const MeasurementGrid& meas, CellGrid& grid,
                                       std::vector<std::int32_t>* converted) const {
  std::size_t n = 0;
  for (std::size_t k = 0; k < meas.size(); ++k) {
    if (meas.cls[k] == MeasClass::kUnknown) continue;  // only cells the scan observed
    if (observe(grid, meas.cell[k])) {
      ++n;
      if (converted) converted->push_back(meas.cell[k]);
    }
  }
  return n;
}

}  // namespace rdogm::dogm
