// The measurement grid of one scan (eqs. 2-3 and 12-14): the cells C_meas = {C_unk, C_free, C_occ}
// found by an inverse sensor model, each with its associated detection, its distance to it (eq. 5)
// and, after the cell-state computation, its measurement vector [unk, free, static, dyn].
#pragma once

#include <cstdint>
#include <vector>

namespace rdogm::dogm {

enum class MeasClass : std::uint8_t { kUnknown = 0, kFree = 1, kOccupied = 2 };

/// Sparse structure of arrays: one entry per measured cell, each cell at most once.
struct MeasurementGrid {
  std::vector<std::int32_t> cell;  ///< grid cell index
  std::vector<MeasClass> cls;      ///< C_unk / C_free / C_occ
  std::vector<std::int32_t> det;   ///< associated (nearest) detection, -1 if none
  std::vector<float> dist_m;       ///< eq. 5, distance from the cell centre to det (inf if none)
  // Measurement masses after eqs. 6-12 (and 14): [unknown, free, static, dynamic], sum 1.
  std::vector<float> m_u, m_f, m_s, m_d;

  std::size_t size() const { return cell.size(); }
  void clear() {
    cell.clear();
    cls.clear();
    det.clear();
    dist_m.clear();
    m_u.clear();
    m_f.clear();
    m_s.clear();
    m_d.clear();
  }
  void reserve(std::size_t n) {
    cell.reserve(n);
    cls.reserve(n);
    det.reserve(n);
    dist_m.reserve(n);
    m_u.reserve(n);
    m_f.reserve(n);
    m_s.reserve(n);
    m_d.reserve(n);
  }
  void push(std::int32_t c, MeasClass k, std::int32_t d, float dist) {
    cell.push_back(c);
    cls.push_back(k);
    det.push_back(d);
    dist_m.push_back(dist);
    m_u.push_back(1.0f);
    m_f.push_back(0.0f);
    m_s.push_back(0.0f);
    m_d.push_back(0.0f);
  }
};

}  // namespace rdogm::dogm
