#include "rdogm/dogm/cell_grid.hpp"

#include <algorithm>
#include <cstring>

#include "clones.hpp"

namespace rdogm::dogm {

void CellGrid::resize(int width, int height) {
  width_ = width;
  height_ = height;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  for (auto* v : {&p_unknown, &p_free, &p_static, &p_dynamic}) v->assign(n, 0.0f);
  for (auto* v : {&free_run, &static_run, &free_before}) v->assign(n, 0);
  for (auto& v : scratch4_) v.assign(n, 0.0f);
  scratch_u8_.assign(n, 0);
  last_occupied_us.clear();  // only after enableOccupiedHold
  last_occupied_vr.clear();
  scratch_i64_.clear();
  fillUnknown();
}

void CellGrid::enableOccupiedHold() {
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  last_occupied_us.assign(n, kNeverUs);
  last_occupied_vr.assign(n, 0.0f);
  scratch_i64_.assign(n, kNeverUs);
}

void CellGrid::fillUnknown() {
  std::fill(p_unknown.begin(), p_unknown.end(), 1.0f);
  std::fill(p_free.begin(), p_free.end(), 0.0f);
  std::fill(p_static.begin(), p_static.end(), 0.0f);
  std::fill(p_dynamic.begin(), p_dynamic.end(), 0.0f);
  std::fill(free_run.begin(), free_run.end(), 0);
  std::fill(static_run.begin(), static_run.end(), 0);
  std::fill(free_before.begin(), free_before.end(), 0);
  std::fill(last_occupied_us.begin(), last_occupied_us.end(), kNeverUs);
  std::fill(last_occupied_vr.begin(), last_occupied_vr.end(), 0.0f);
}

template <typename T>
void CellGrid::shiftArray(std::vector<T>& a, std::vector<T>& scratch, int dcol, int drow, T fill) {
  const int w = width_;
  const int h = height_;
  for (int r = 0; r < h; ++r) {
    T* dst = scratch.data() + static_cast<std::size_t>(r) * w;
    const int src_r = r + drow;
    if (src_r < 0 || src_r >= h) {
      std::fill(dst, dst + w, fill);
      continue;
    }
    const T* src = a.data() + static_cast<std::size_t>(src_r) * w;
    // new col c takes old col c + dcol
    const int c0 = std::max(0, -dcol);
    const int c1 = std::min(w, w - dcol);
    if (c1 <= c0) {
      std::fill(dst, dst + w, fill);
      continue;
    }
    std::fill(dst, dst + c0, fill);
    std::memcpy(dst + c0, src + c0 + dcol, sizeof(T) * static_cast<std::size_t>(c1 - c0));
    std::fill(dst + c1, dst + w, fill);
  }
  a.swap(scratch);
}

void CellGrid::shift(int dcol, int drow) {
  if (dcol == 0 && drow == 0) return;
  shiftArray(p_unknown, scratch4_[0], dcol, drow, 1.0f);
  shiftArray(p_free, scratch4_[0], dcol, drow, 0.0f);
  shiftArray(p_static, scratch4_[0], dcol, drow, 0.0f);
  shiftArray(p_dynamic, scratch4_[0], dcol, drow, 0.0f);
  shiftArray(free_run, scratch_u8_, dcol, drow, std::uint8_t{0});
  shiftArray(static_run, scratch_u8_, dcol, drow, std::uint8_t{0});
  shiftArray(free_before, scratch_u8_, dcol, drow, std::uint8_t{0});
  if (!last_occupied_us.empty()) {
    shiftArray(last_occupied_us, scratch_i64_, dcol, drow, kNeverUs);
    shiftArray(last_occupied_vr, scratch4_[0], dcol, drow, 0.0f);
  }
}

namespace {
// Eq. 17 for cells without velocity information over one row; restrict parameters so the loop is
// vectorised without run-time alias checks.
RDOGM_CLONES void decayRow(const float* __restrict su, const float* __restrict sf,
                           const float* __restrict ss, const float* __restrict sd,
                           float* __restrict du, float* __restrict df, float* __restrict ds,
                           float* __restrict dd, std::size_t n, float uf, float us, float ud) {
  const float kf = 1.0f - uf, ks = 1.0f - us, kd = 1.0f - ud;
  for (std::size_t c = 0; c < n; ++c) {
    const float f = sf[c], s = ss[c], d = sd[c];
    du[c] = su[c] + (uf * f + us * s + ud * d);
    df[c] = kf * f;
    ds[c] = ks * s;
    dd[c] = kd * d;
  }
}
}  // namespace

namespace {
RDOGM_CLONES void decayInPlace(float* __restrict pu, float* __restrict pf, float* __restrict ps,
                               float* __restrict pd, std::size_t n, float uf, float us, float ud) {
  const float kf = 1.0f - uf, ks = 1.0f - us, kd = 1.0f - ud;
  for (std::size_t c = 0; c < n; ++c) {  // branch-free, vectorised
    const float f = pf[c], s = ps[c], d = pd[c];
    pu[c] += uf * f + us * s + ud * d;
    pf[c] = kf * f;
    ps[c] = ks * s;
    pd[c] = kd * d;
  }
}
}  // namespace

void CellGrid::decay(float uf, float us, float ud) {
  decayInPlace(p_unknown.data(), p_free.data(), p_static.data(), p_dynamic.data(), p_unknown.size(),
               uf, us, ud);
}

void CellGrid::decayAndShift(float uf, float us, float ud, int dcol, int drow) {
  if (dcol == 0 && drow == 0) {
    decay(uf, us, ud);
    return;
  }
  // One pass: read the old cell (c + dcol, r + drow), decay it exactly as decay() does, write the
  // new cell; entering cells are unknown. Same values as decay() followed by shift().
  const int w = width_, h = height_;
  const int c0 = std::max(0, -dcol);
  const int c1 = std::min(w, w - dcol);
  for (int r = 0; r < h; ++r) {
    const std::size_t row = static_cast<std::size_t>(r) * w;
    float* du = scratch4_[0].data() + row;
    float* df = scratch4_[1].data() + row;
    float* ds = scratch4_[2].data() + row;
    float* dd = scratch4_[3].data() + row;
    const int src_r = r + drow;
    if (src_r < 0 || src_r >= h || c1 <= c0) {
      std::fill(du, du + w, 1.0f);
      std::fill(df, df + w, 0.0f);
      std::fill(ds, ds + w, 0.0f);
      std::fill(dd, dd + w, 0.0f);
      continue;
    }
    const std::size_t src = static_cast<std::size_t>(src_r) * w + dcol;
    const float* su = p_unknown.data() + src;
    const float* sf = p_free.data() + src;
    const float* ss = p_static.data() + src;
    const float* sd = p_dynamic.data() + src;
    std::fill(du, du + c0, 1.0f);
    std::fill(df, df + c0, 0.0f);
    std::fill(ds, ds + c0, 0.0f);
    std::fill(dd, dd + c0, 0.0f);
    decayRow(su + c0, sf + c0, ss + c0, sd + c0, du + c0, df + c0, ds + c0, dd + c0,
             static_cast<std::size_t>(c1 - c0), uf, us, ud);
    std::fill(du + c1, du + w, 1.0f);
    std::fill(df + c1, df + w, 0.0f);
    std::fill(ds + c1, ds + w, 0.0f);
    std::fill(dd + c1, dd + w, 0.0f);
  }
  p_unknown.swap(scratch4_[0]);
  p_free.swap(scratch4_[1]);
  p_static.swap(scratch4_[2]);
  p_dynamic.swap(scratch4_[3]);
  shiftArray(free_run, scratch_u8_, dcol, drow, std::uint8_t{0});
  shiftArray(static_run, scratch_u8_, dcol, drow, std::uint8_t{0});
  shiftArray(free_before, scratch_u8_, dcol, drow, std::uint8_t{0});
  if (!last_occupied_us.empty()) {
    shiftArray(last_occupied_us, scratch_i64_, dcol, drow, kNeverUs);
    shiftArray(last_occupied_vr, scratch4_[0], dcol, drow, 0.0f);
  }
}

}  // namespace rdogm::dogm
