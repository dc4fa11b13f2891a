#include "rdogm/dogm/state_correction.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>

#include "cell_kernels.hpp"
#include "rdogm/dogm/probability.hpp"

namespace rdogm::dogm {

namespace {
// n bytes set to 0. The rows of a neighbourhood are short (11 bytes for radius 5): two
// overlapping 8-byte stores instead of a memset call or a byte loop (the rule runs for thousands
// of cells per scan).
inline void zeroBytes(std::uint8_t* p, int n) {
  const std::uint64_t zero = 0;
  if (n >= 8 && n <= 16) {
    std::memcpy(p, &zero, 8);
    std::memcpy(p + n - 8, &zero, 8);
  } else if (n > 16) {
    std::memset(p, 0, static_cast<std::size_t>(n));
  } else {
    for (int i = 0; i < n; ++i) p[i] = 0;
  }
}

// 0x80 in each byte of x greater than t, 0 elsewhere (t <= 127): the low seven bits plus 127 - t
// reach the high bit exactly when they exceed t, without a carry into the next byte; a byte whose
// own high bit is set exceeds t anyway.
inline std::uint64_t bytesAbove(std::uint64_t x, int t) {
  constexpr std::uint64_t kOnes = ~std::uint64_t{0} / 255;
  const std::uint64_t low = x & (kOnes * 0x7f);
  return ((low + kOnes * static_cast<std::uint64_t>(127 - t)) | x) & (kOnes * 0x80);
}

// er[i] = 1 where fr[i] > t or fb[i] > t, for the n bytes of one neighbourhood row; other bytes
// of er unchanged. Rows of 8 to 16 bytes (radius 4 to 7 inside the grid) as two overlapping
// 8-byte words.
inline void markAbove(const std::uint8_t* fr, const std::uint8_t* fb, std::uint8_t* er, int n,
                      int t) {
  if (n >= 8 && n <= 16 && t >= 0 && t <= 127) {
    for (const int off : {0, n - 8}) {
      std::uint64_t a = 0, b = 0, e = 0;
      std::memcpy(&a, fr + off, 8);
      std::memcpy(&b, fb + off, 8);
      // A byte of a | b is at least each of the two: no byte of it above t, none of either is
      // (the common case: a wall's neighbourhood cleared in the scan before).
      if (bytesAbove(a | b, t) == 0) continue;
      const std::uint64_t flags = (bytesAbove(a, t) | bytesAbove(b, t)) >> 7;
      std::memcpy(&e, er + off, 8);
      e |= flags;
      std::memcpy(er + off, &e, 8);
    }
    return;
  }
  for (int i = 0; i < n; ++i) {
    if (fr[i] > t || fb[i] > t) er[i] = 1;
  }
}
}  // namespace

double StateCorrection::pMoving(double speed_mps) const {
  return probMoving(speed_mps, p_.velocity_threshold_mps, p_.velocity_sigma_mps);
}

void StateCorrection::correct(double s_l, double d_l, double p_moving, double p_still,
                              double& m_static, double& m_dyn) {
  kernel::correct(s_l, d_l, p_moving, p_still, m_static, m_dyn);
}

std::size_t StateCorrection::apply(MeasurementGrid& meas, const ParticleSet& particles) const {
  std::size_t changed = 0;
  const std::size_t n = meas.size();
  for (std::size_t k = 0; k < n; ++k) {
    if (kernel::correctCell(p_, meas, k, particles)) ++changed;
  }
  return changed;
}

FalseStaticDetector::Counts FalseStaticDetector::countsAt(const DynabloxParams& p, double rate_hz) {
  Counts n;
  n.t_free = p.t_free_observations;
  if (!(rate_hz > 0.0) || !std::isfinite(rate_hz)) return n;
  // A positive time is at least one observation; 0 stays 0 (off).
  const auto count = [&](double t_s) {
    if (!(t_s > 0.0)) return 0;
    return static_cast<int>(std::clamp(std::llround(t_s * rate_hz), 1LL, 250LL));
  };
  n.t_static = std::max(1, count(p.t_static_s));
  n.neighbour_static = count(p.neighbour_static_s);
  n.neighbour_keeps_free = count(p.neighbour_keeps_free_s);
  return n;
}

bool FalseStaticDetector::observe(CellGrid& g, int c, bool implicit_free) const {
  const int cls = g.argmax(c);
  auto inc = [](std::uint8_t& v) {
    if (v < 255) ++v;
  };
  const int t_static = n_.t_static;
  // A converted cell stays latched (keeps being converted) until high-confidence free space shows
  // that the object has left.
  const bool latched = g.static_run[c] > t_static && g.free_before[c] > n_.t_free;
  if (cls == kF) {
    if (g.p_free[c] >= p_.free_confidence && (!implicit_free || p_.implicit_free_counts)) {
      inc(g.free_run[c]);
      // The run passes T_free + 1 once (the rule's clearing restarts it at 0): the cell is road
      // with a history of its own again.
      if (g.free_run[c] == n_.t_free + 1) g.history_erased[c] = 0;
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
    if (g.static_run[c] > t_static && g.free_before[c] > n_.t_free) {
      g.p_dynamic[c] += g.p_static[c];
      g.p_static[c] = 0.0f;
      return true;
    }
    if (n_.neighbour_static > 0 && g.static_run[c] >= n_.neighbour_static &&
        (p_.neighbour_rule_chains || g.history_erased[c] == 0)) {
      clearNeighbourFreeHistory(g, c);
    }
    return false;
  }
  if (latched) {  // dynamic or unknown while the object stays
    inc(g.static_run[c]);
    return false;
  }
  g.static_run[c] = 0;
  if (cls == kD && !p_.dynamic_keeps_free_history) g.free_run[c] = 0;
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
  const int len = c1 - c0 + 1;
  const int keep = n_.neighbour_keeps_free;
  for (int y = r0; y <= r1; ++y) {
    const std::size_t row = static_cast<std::size_t>(y) * w + c0;
    if (!p_.neighbour_rule_chains) {
      // Mark what this clearing takes from a cell that it would have converted (the histories
      // a kept one survives are not taken).
      std::uint8_t* er = g.history_erased.data() + row;
      const std::uint8_t* fr = g.free_run.data() + row;
      const std::uint8_t* fb = g.free_before.data() + row;
      if (keep <= 0) {
        markAbove(fr, fb, er, len, n_.t_free);
      } else {
        for (int i = 0; i < len; ++i) {
          const int hist = std::max(fr[i], fb[i]);
          if (hist > n_.t_free && hist < keep) er[i] = 1;
        }
      }
    }
    if (keep <= 0) {
      zeroBytes(g.free_run.data() + row, len);
      zeroBytes(g.free_before.data() + row, len);
      continue;
    }
    std::uint8_t* fr = g.free_run.data() + row;
    std::uint8_t* fb = g.free_before.data() + row;
    for (int i = 0; i < len; ++i) {
      fr[i] = fr[i] >= keep ? fr[i] : 0;
      fb[i] = fb[i] >= keep ? fb[i] : 0;
    }
  }
}

std::size_t FalseStaticDetector::apply(const MeasurementGrid& meas, CellGrid& grid,
                                       std::vector<std::int32_t>* converted) const {
  std::size_t n = 0;
  for (std::size_t k = 0; k < meas.size(); ++k) {
    if (meas.cls[k] == MeasClass::kUnknown) continue;  // only cells the scan observed
    if (observe(grid, meas.cell[k], meas.implicit[k] != 0)) {
      ++n;
      if (converted) converted->push_back(meas.cell[k]);
    }
  }
  return n;
}

}  // namespace rdogm::dogm
