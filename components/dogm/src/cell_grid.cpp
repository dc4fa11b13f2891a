#include "rdogm/dogm/cell_grid.hpp"

#include <algorithm>
#include <cstring>

namespace rdogm::dogm {

void CellGrid::resize(int width, int height) {
  width_ = width;
  height_ = height;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  for (auto* v : {&p_unknown, &p_free, &p_static, &p_dynamic}) v->assign(n, 0.0f);
  for (auto* v : {&free_run, &static_run, &free_before}) v->assign(n, 0);
  scratch_f_.assign(n, 0.0f);
  scratch_u8_.assign(n, 0);
  fillUnknown();
}

void CellGrid::fillUnknown() {
  std::fill(p_unknown.begin(), p_unknown.end(), 1.0f);
  std::fill(p_free.begin(), p_free.end(), 0.0f);
  std::fill(p_static.begin(), p_static.end(), 0.0f);
  std::fill(p_dynamic.begin(), p_dynamic.end(), 0.0f);
  std::fill(free_run.begin(), free_run.end(), 0);
  std::fill(static_run.begin(), static_run.end(), 0);
  std::fill(free_before.begin(), free_before.end(), 0);
}

int CellGrid::argmax(int cell) const {
  return argmax4(p_unknown[cell], p_free[cell], p_static[cell], p_dynamic[cell]);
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
  shiftArray(p_unknown, scratch_f_, dcol, drow, 1.0f);
  shiftArray(p_free, scratch_f_, dcol, drow, 0.0f);
  shiftArray(p_static, scratch_f_, dcol, drow, 0.0f);
  shiftArray(p_dynamic, scratch_f_, dcol, drow, 0.0f);
  shiftArray(free_run, scratch_u8_, dcol, drow, std::uint8_t{0});
  shiftArray(static_run, scratch_u8_, dcol, drow, std::uint8_t{0});
  shiftArray(free_before, scratch_u8_, dcol, drow, std::uint8_t{0});
}

}  // namespace rdogm::dogm
