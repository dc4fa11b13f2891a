// Geometry of the ego-centred, world-axis-aligned grid (III-A).
#pragma once

#include <cmath>
#include <cstdint>

namespace rdogm::dogm {

/// Cell (col, row) has index row * width + col; its lower-left corner is at
/// (origin_x_m + col * resolution_m, origin_y_m + row * resolution_m) in the world frame.
/// The origin always lies on the lattice anchor + k * resolution fixed at the last reset, so the
/// sub-cell position of the ego is never lost when the grid follows it.
struct GridGeometry {
  int width = 0;   ///< cells along world x
  int height = 0;  ///< cells along world y
  double resolution_m = 0.2;
  double origin_x_m = 0.0;
  double origin_y_m = 0.0;

  int numCells() const { return width * height; }
  bool inside(int col, int row) const {
    return col >= 0 && row >= 0 && col < width && row < height;
  }
  /// Column of world x (may be outside [0, width)).
  int colOf(double x_m) const {
    return static_cast<int>(std::floor((x_m - origin_x_m) / resolution_m));
  }
  int rowOf(double y_m) const {
    return static_cast<int>(std::floor((y_m - origin_y_m) / resolution_m));
  }
  /// Cell index of a world position, or -1 outside the grid (or not finite).
  std::int32_t cellIndex(double x_m, double y_m) const {
    const double fc = (x_m - origin_x_m) / resolution_m;
    const double fr = (y_m - origin_y_m) / resolution_m;
    if (!(fc >= 0.0 && fr >= 0.0 && fc < width && fr < height)) return -1;
    return static_cast<std::int32_t>(static_cast<int>(fr) * width + static_cast<int>(fc));
  }
  int colOfIndex(std::int32_t idx) const { return idx % width; }
  int rowOfIndex(std::int32_t idx) const { return idx / width; }
  double cellCenterX(int col) const { return origin_x_m + (col + 0.5) * resolution_m; }
  double cellCenterY(int row) const { return origin_y_m + (row + 0.5) * resolution_m; }
  void cellCenter(std::int32_t idx, double& x_m, double& y_m) const {
    x_m = cellCenterX(colOfIndex(idx));
    y_m = cellCenterY(rowOfIndex(idx));
  }
};

}  // namespace rdogm::dogm
