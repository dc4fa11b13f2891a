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
  for (auto* v : {&free_run, &static_run, &free_before, &history_erased}) v->assign(n, 0);
  for (auto& v : row_tmp_) v.assign(static_cast<std::size_t>(width), 0.0f);
  last_occupied_us.clear();  // only after enableOccupiedHold
  last_occupied_vr.clear();
  fillUnknown();
}

void CellGrid::enableOccupiedHold() {
  const std::size_t n = static_cast<std::size_t>(width_) * static_cast<std::size_t>(height_);
  last_occupied_us.assign(n, kNeverUs);
  last_occupied_vr.assign(n, 0.0f);
}

void CellGrid::fillUnknown() {
  std::fill(p_unknown.begin(), p_unknown.end(), 1.0f);
  std::fill(p_free.begin(), p_free.end(), 0.0f);
  std::fill(p_static.begin(), p_static.end(), 0.0f);
  std::fill(p_dynamic.begin(), p_dynamic.end(), 0.0f);
  std::fill(free_run.begin(), free_run.end(), 0);
  std::fill(static_run.begin(), static_run.end(), 0);
  std::fill(free_before.begin(), free_before.end(), 0);
  std::fill(history_erased.begin(), history_erased.end(), 0);
  std::fill(last_occupied_us.begin(), last_occupied_us.end(), kNeverUs);
  std::fill(last_occupied_vr.begin(), last_occupied_vr.end(), 0.0f);
}

namespace {
// Order of the rows of an in-place shift: new row r takes old row r + drow, so ascending rows for
// drow >= 0 (the source row is not written yet) and descending ones for drow < 0.
template <typename F>
void forRows(int h, int drow, F&& f) {
  if (drow >= 0) {
    for (int r = 0; r < h; ++r) f(r);
  } else {
    for (int r = h - 1; r >= 0; --r) f(r);
  }
}
}  // namespace

template <typename T>
void CellGrid::shiftArray(std::vector<T>& a, int dcol, int drow, T fill) {
  // In place (no second buffer): row by row in forRows() order, memmove within a row.
  const int w = width_;
  const int h = height_;
  const int c0 = std::max(0, -dcol);
  const int c1 = std::min(w, w - dcol);
  forRows(h, drow, [&](int r) {
    T* dst = a.data() + static_cast<std::size_t>(r) * w;
    const int src_r = r + drow;
    if (src_r < 0 || src_r >= h || c1 <= c0) {
      std::fill(dst, dst + w, fill);
      return;
    }
    const T* src = a.data() + static_cast<std::size_t>(src_r) * w;
    // new col c takes old col c + dcol
    std::memmove(dst + c0, src + c0 + dcol, sizeof(T) * static_cast<std::size_t>(c1 - c0));
    std::fill(dst, dst + c0, fill);
    std::fill(dst + c1, dst + w, fill);
  });
}

void CellGrid::shift(int dcol, int drow) {
  if (dcol == 0 && drow == 0) return;
  shiftArray(p_unknown, dcol, drow, 1.0f);
  shiftArray(p_free, dcol, drow, 0.0f);
  shiftArray(p_static, dcol, drow, 0.0f);
  shiftArray(p_dynamic, dcol, drow, 0.0f);
  shiftArray(free_run, dcol, drow, std::uint8_t{0});
  shiftArray(static_run, dcol, drow, std::uint8_t{0});
  shiftArray(free_before, dcol, drow, std::uint8_t{0});
  shiftArray(history_erased, dcol, drow, std::uint8_t{0});
  if (!last_occupied_us.empty()) {
    shiftArray(last_occupied_us, dcol, drow, kNeverUs);
    shiftArray(last_occupied_vr, dcol, drow, 0.0f);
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
  // One pass, in place: read the old cell (c + dcol, r + drow), decay it exactly as decay() does,
  // write the new cell; entering cells are unknown. Same values as decay() followed by shift().
  // Rows in forRows() order; the source and destination rows differ when drow != 0, and for
  // drow == 0 the source span is copied to a row buffer first (decayRow's arrays do not overlap).
  const int w = width_, h = height_;
  const int c0 = std::max(0, -dcol);
  const int c1 = std::min(w, w - dcol);
  float* const arr[4] = {p_unknown.data(), p_free.data(), p_static.data(), p_dynamic.data()};
  const float fills[4] = {1.0f, 0.0f, 0.0f, 0.0f};
  const std::size_t len = c1 > c0 ? static_cast<std::size_t>(c1 - c0) : 0;
  forRows(h, drow, [&](int r) {
    const std::size_t row = static_cast<std::size_t>(r) * w;
    const int src_r = r + drow;
    if (src_r < 0 || src_r >= h || c1 <= c0) {
      for (int k = 0; k < 4; ++k) std::fill(arr[k] + row, arr[k] + row + w, fills[k]);
      return;
    }
    const std::size_t src = static_cast<std::size_t>(src_r) * w + dcol + c0;
    const float* s[4];
    for (int k = 0; k < 4; ++k) {
      if (drow == 0) {
        std::memcpy(row_tmp_[k].data(), arr[k] + src, sizeof(float) * len);
        s[k] = row_tmp_[k].data();
      } else {
        s[k] = arr[k] + src;
      }
    }
    decayRow(s[0], s[1], s[2], s[3], arr[0] + row + c0, arr[1] + row + c0, arr[2] + row + c0,
             arr[3] + row + c0, len, uf, us, ud);
    for (int k = 0; k < 4; ++k) {
      std::fill(arr[k] + row, arr[k] + row + c0, fills[k]);
      std::fill(arr[k] + row + c1, arr[k] + row + w, fills[k]);
    }
  });
  shiftArray(free_run, dcol, drow, std::uint8_t{0});
  shiftArray(static_run, dcol, drow, std::uint8_t{0});
  shiftArray(free_before, dcol, drow, std::uint8_t{0});
  shiftArray(history_erased, dcol, drow, std::uint8_t{0});
  if (!last_occupied_us.empty()) {
    shiftArray(last_occupied_us, dcol, drow, kNeverUs);
    shiftArray(last_occupied_vr, dcol, drow, 0.0f);
  }
}

}  // namespace rdogm::dogm
