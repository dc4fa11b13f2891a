// Per-cell state of the dynamic grid as structure-of-arrays (III-A): the probabilities of the four
// states unknown / free / static / dynamic, and the Radar-Dynablox history counters.
#pragma once

#include <cstdint>
#include <limits>
#include <vector>

#include "rdogm/dogm/grid_geometry.hpp"

namespace rdogm::dogm {

/// Index of each state in the four-vectors used throughout the core (eq. 13 order).
enum StateIndex : int { kU = 0, kF = 1, kS = 2, kD = 3 };

/// argmax of a four-vector (ties: lower index). For floats the comparisons are those of the values
/// converted to double (exact), without the conversions.
template <typename T>
inline int argmax4(T u, T f, T s, T d) {
  int best = kU;
  T v = u;
  if (f > v) {
    best = kF;
    v = f;
  }
  if (s > v) {
    best = kS;
    v = s;
  }
  if (d > v) best = kD;
  return best;
}

class CellGrid {
 public:
  void resize(int width, int height);
  /// Allocates last_occupied_us (DogmFilter always does); without it the array stays empty.
  void enableOccupiedHold();
  /// Every cell unknown (P(unk) = 1), history cleared.
  void fillUnknown();
  /// Moves the content so that new cell (c, r) holds old cell (c + dcol, r + drow); cells that
  /// enter the window are unknown with an empty history. In place (no second buffer, no
  /// allocation).
  void shift(int dcol, int drow);
  /// Eq. 17 for cells without velocity information (the transition to unknown over one step:
  /// free/static/dynamic -> unknown with probabilities uf/us/ud) applied to every cell.
  void decay(float uf, float us, float ud);
  /// decay() then shift(dcol, drow) in one pass over the arrays (same values, half the traffic).
  void decayAndShift(float uf, float us, float ud, int dcol, int drow);

  int width() const { return width_; }
  int height() const { return height_; }
  int numCells() const { return width_ * height_; }

  // Dense state, each in [0, 1], the four summing to 1 per cell.
  std::vector<float> p_unknown, p_free, p_static, p_dynamic;
  // Radar-Dynablox history (counts of consecutive observed cycles, saturating at 255).
  std::vector<std::uint8_t> free_run;     ///< consecutive cycles of high-confidence free space
  std::vector<std::uint8_t> static_run;   ///< consecutive cycles classified static
  std::vector<std::uint8_t> free_before;  ///< free_run when the current static run started
  /// 1: a free history long enough to convert the cell was cleared by the neighbour rule, and the
  /// cell has not been free that long since (it does not clear its own neighbours).
  std::vector<std::uint8_t> history_erased;
  /// Time of the last scan that measured the cell occupied (kNeverUs: never); empty unless
  /// enableOccupiedHold() was called (DogmFilter: always; read by the occupied hold and by the
  /// object extraction).
  std::vector<std::int64_t> last_occupied_us;
  /// |range rate| of the detection of that measurement (m/s); allocated with last_occupied_us.
  std::vector<float> last_occupied_vr;
  static constexpr std::int64_t kNeverUs = std::numeric_limits<std::int64_t>::min() / 4;

  /// argmax of the four states of a cell (ties: the lower index, unknown first).
  int argmax(int cell) const {
    return argmax4(p_unknown[cell], p_free[cell], p_static[cell], p_dynamic[cell]);
  }

 private:
  template <typename T>
  void shiftArray(std::vector<T>& a, int dcol, int drow, T fill);
  int width_ = 0;
  int height_ = 0;
  std::vector<float> row_tmp_[4];  ///< one row per state array (decayAndShift with drow == 0)
};

}  // namespace rdogm::dogm
