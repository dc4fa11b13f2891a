#include "rdogm/dogm/particle_set.hpp"

#include <algorithm>
#include <cmath>

namespace rdogm::dogm {

void ParticleSet::clear() {
  x_m.clear();
  y_m.clear();
  vx_mps.clear();
  vy_mps.clear();
  weight.clear();
  birth_us.clear();
  cell.clear();
  clearCounts();
}

void ParticleSet::clearCounts() {
  for (const std::int32_t c : occupied_) count_[c] = 0;
  occupied_.clear();
}

void ParticleSet::reserve(std::size_t n) {
  for (auto* v : {&x_m, &y_m, &bx_, &by_}) v->reserve(n);
  for (auto* v : {&vx_mps, &vy_mps, &weight, &bvx_, &bvy_, &bw_}) v->reserve(n);
  birth_us.reserve(n);
  bbirth_.reserve(n);
  cell.reserve(n);
  bcell_.reserve(n);
}

void ParticleSet::push(double x, double y, float vx, float vy, float w, std::int64_t birth,
                       std::int32_t c) {
  x_m.push_back(x);
  y_m.push_back(y);
  vx_mps.push_back(vx);
  vy_mps.push_back(vy);
  weight.push_back(w);
  birth_us.push_back(birth);
  cell.push_back(c);
}

void ParticleSet::resetIndex(int num_cells) {
  x_m.clear();
  y_m.clear();
  vx_mps.clear();
  vy_mps.clear();
  weight.clear();
  birth_us.clear();
  cell.clear();
  start_.assign(static_cast<std::size_t>(num_cells), 0u);
  count_.assign(static_cast<std::size_t>(num_cells), 0u);
  occupied_.clear();
}

void ParticleSet::swapBuffers() {
  x_m.swap(bx_);
  y_m.swap(by_);
  vx_mps.swap(bvx_);
  vy_mps.swap(bvy_);
  weight.swap(bw_);
  birth_us.swap(bbirth_);
  cell.swap(bcell_);
}

void ParticleSet::rebuildIndex() {
  // `cell` is grouped by ascending cell here (output of resamplePerCell).
  clearCounts();
  const std::size_t n = size();
  std::size_t i = 0;
  while (i < n) {
    const std::int32_t c = cell[i];
    std::size_t e = i + 1;
    while (e < n && cell[e] == c) ++e;
    occupied_.push_back(c);
    start_[c] = static_cast<std::uint32_t>(i);
    count_[c] = static_cast<std::uint32_t>(e - i);
    i = e;
  }
}

void ParticleSet::sortByCell() {
  const std::size_t nc = count_.size();
  clearCounts();
  std::size_t kept = 0;
  for (const std::int32_t c : cell) {
    if (c < 0 || static_cast<std::size_t>(c) >= nc) continue;
    if (count_[c]++ == 0) occupied_.push_back(c);
    ++kept;
  }
  // Mostly sorted already (particles move little between updates).
  if (!std::is_sorted(occupied_.begin(), occupied_.end())) {
    std::sort(occupied_.begin(), occupied_.end());
  }
  std::uint32_t off = 0;
  for (const std::int32_t c : occupied_) {
    start_[c] = off;  // used as the write cursor below, restored afterwards
    off += count_[c];
  }
  bx_.resize(kept);
  by_.resize(kept);
  bvx_.resize(kept);
  bvy_.resize(kept);
  bw_.resize(kept);
  bbirth_.resize(kept);
  bcell_.resize(kept);
  const std::size_t n = size();
  for (std::size_t i = 0; i < n; ++i) {
    const std::int32_t c = cell[i];
    if (c < 0 || static_cast<std::size_t>(c) >= nc) continue;
    const std::uint32_t j = start_[c]++;
    bx_[j] = x_m[i];
    by_[j] = y_m[i];
    bvx_[j] = vx_mps[i];
    bvy_[j] = vy_mps[i];
    bw_[j] = weight[i];
    bbirth_[j] = birth_us[i];
    bcell_[j] = c;
  }
  for (const std::int32_t c : occupied_) start_[c] -= count_[c];
  swapBuffers();
}

bool ParticleSet::cellMeanVelocity(int c, double& vx, double& vy) const {
  const std::uint32_t b = cellBegin(c), e = cellEnd(c);
  if (b == e) return false;
  double sw = 0.0, sx = 0.0, sy = 0.0;
  for (std::uint32_t i = b; i < e; ++i) {
    sw += weight[i];
    sx += weight[i] * vx_mps[i];
    sy += weight[i] * vy_mps[i];
  }
  if (!(sw > 0.0)) {  // no weight: plain mean
    sx = sy = 0.0;
    for (std::uint32_t i = b; i < e; ++i) {
      sx += vx_mps[i];
      sy += vy_mps[i];
    }
    sw = static_cast<double>(e - b);
  }
  vx = sx / sw;
  vy = sy / sw;
  return true;
}

double ParticleSet::cellWeight(int c) const {
  double s = 0.0;
  for (std::uint32_t i = cellBegin(c); i < cellEnd(c); ++i) s += weight[i];
  return s;
}

void ParticleSet::resamplePerCell(const float* target_mass, int max_per_cell, double min_mass,
                                  Rng& rng) {
  const std::size_t n = size();
  bx_.clear();
  by_.clear();
  bvx_.clear();
  bvy_.clear();
  bw_.clear();
  bbirth_.clear();
  bcell_.clear();
  std::size_t i = 0;
  while (i < n) {
    const std::int32_t c = cell[i];
    std::size_t e = i + 1;
    while (e < n && cell[e] == c) ++e;
    const std::size_t cnt = e - i;
    const double mass = target_mass[c];
    if (mass >= min_mass && mass > 0.0) {
      const std::size_t n_out = std::min<std::size_t>(cnt, static_cast<std::size_t>(max_per_cell));
      double total = 0.0;
      for (std::size_t k = i; k < e; ++k) total += std::max(0.0f, weight[k]);
      const bool uniform = !(total > 0.0) || !std::isfinite(total);
      if (uniform) total = static_cast<double>(cnt);
      const double step = total / static_cast<double>(n_out);
      double target = rng.uniform() * step;  // systematic: one random offset per cell
      double cum = uniform ? 1.0 : std::max(0.0f, weight[i]);
      std::size_t j = i;
      const float w_out = static_cast<float>(mass / static_cast<double>(n_out));
      for (std::size_t k = 0; k < n_out; ++k) {
        while (cum < target && j + 1 < e) {
          ++j;
          cum += uniform ? 1.0 : std::max(0.0f, weight[j]);
        }
        bx_.push_back(x_m[j]);
        by_.push_back(y_m[j]);
        bvx_.push_back(vx_mps[j]);
        bvy_.push_back(vy_mps[j]);
        bw_.push_back(w_out);
        bbirth_.push_back(birth_us[j]);
        bcell_.push_back(c);
        target += step;
      }
    }
    i = e;
  }
  swapBuffers();
  rebuildIndex();
}

}  // namespace rdogm::dogm
