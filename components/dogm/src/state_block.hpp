// The arithmetic of the state step over a block of measured cells: eqs. 6-12 (masses) and the
// grid update (combine), four cells at a time with AVX2 where the CPU has it, else with the scalar
// kernels of cell_kernels.hpp. The vector code performs the same IEEE double operations in the same
// order as the scalar kernels (branches become selects of values computed the same way; no FMA),
// so both give the same floats. Internal header: not installed.
#pragma once

#include <cstddef>

#include "rdogm/dogm/cell_grid.hpp"
#include "rdogm/dogm/detections.hpp"
#include "rdogm/dogm/measurement_grid.hpp"
#include "rdogm/dogm/params.hpp"

namespace rdogm::dogm::block {

constexpr int kSize = 256;  ///< cells per block (the scratch stays in L1)

/// Per-cell inputs gathered by the caller for entries [k0, k0 + n) of the measurement grid.
struct Scratch {
  alignas(32) double f[kSize];   ///< f_d (eq. 6), 0 without a detection
  alignas(32) double pm[kSize];  ///< P(v_r != 0) of the cell's detection, 0 without one
  alignas(32) double r[kSize];   ///< normalised RCS (eq. 11), 1 without weighting
  /// The cell's state before the update; combine() replaces it with the state after it.
  alignas(32) float pu[kSize], pf[kSize], ps[kSize], pd[kSize];
};

/// The inputs of entries [k0, k0 + n) of the measurement grid: f_d (eqs. 5-6), P(v_r != 0) of the
/// cell's detection (det_p_moving, per detection), its normalised RCS (eq. 11, 1 without
/// weighting) and the cell's prior state from `grid`.
void gather(const StateParams& p, const MeasurementGrid& meas, std::size_t k0, int n,
            const float* det_p_moving, const DetectionSet& dets, const CellGrid& grid, Scratch& s);
/// Eqs. 7-12 and the free-evidence bound: meas.m_u..m_d of entries [k0, k0 + n), n <= kSize.
void masses(const StateParams& p, MeasurementGrid& meas, std::size_t k0, int n, const Scratch& s);
/// The grid update (combine) of entries [k0, k0 + n): prior s.pu..pd, measurement meas.m_*;
/// the result is written to s.pu..pd.
void combine(const MeasurementGrid& meas, std::size_t k0, int n, Scratch& s, double min_p,
             double conflict_to_unknown, double free_to_dynamic);

}  // namespace rdogm::dogm::block
