// Hand-built GridSnapshots and OcTree comparisons for the static map exporter tests.
#pragma once

#include <octomap/OcTree.h>

#include <cmath>
#include <cstdint>
#include <string>

#include "rdogm/common/types.hpp"

namespace rdogm::test {

enum class CellState { kUnknown, kFree, kStatic, kDynamic };

/// A width x height grid at `res`, every cell unknown, its lower-left corner at (ox, oy).
inline GridSnapshot makeGrid(int width, int height, double res, double ox, double oy,
                             std::int64_t t_us) {
  GridSnapshot g;
  g.timestamp_us = t_us;
  g.width = width;
  g.height = height;
  g.resolution_m = res;
  g.origin_x_m = ox;
  g.origin_y_m = oy;
  const std::size_t n = static_cast<std::size_t>(width) * static_cast<std::size_t>(height);
  g.p_unknown.assign(n, 1.0f);
  g.p_free.assign(n, 0.0f);
  g.p_static.assign(n, 0.0f);
  g.p_dynamic.assign(n, 0.0f);
  return g;
}

/// An ego-centred grid whose origin is snapped to whole cells, as the DOGM shifts its window.
inline GridSnapshot makeEgoGrid(int cells, double res, double ego_x, double ego_y,
                                std::int64_t t_us) {
  const double half = 0.5 * cells * res;
  GridSnapshot g = makeGrid(cells, cells, res, std::floor((ego_x - half) / res) * res,
                            std::floor((ego_y - half) / res) * res, t_us);
  g.ego.x_m = ego_x;
  g.ego.y_m = ego_y;
  return g;
}

/// Sets a cell: the named state gets probability `p`, the rest is spread over the other three.
inline void setCell(GridSnapshot& g, int col, int row, CellState s, float p) {
  const std::size_t i = static_cast<std::size_t>(row) * static_cast<std::size_t>(g.width) +
                        static_cast<std::size_t>(col);
  const float rest = (1.0f - p) / 3.0f;
  g.p_unknown[i] = s == CellState::kUnknown ? p : rest;
  g.p_free[i] = s == CellState::kFree ? p : rest;
  g.p_static[i] = s == CellState::kStatic ? p : rest;
  g.p_dynamic[i] = s == CellState::kDynamic ? p : rest;
}

/// The cell containing world point (x, y); false when outside the grid.
inline bool cellAt(const GridSnapshot& g, double x, double y, int& col, int& row) {
  col = static_cast<int>(std::floor((x - g.origin_x_m) / g.resolution_m));
  row = static_cast<int>(std::floor((y - g.origin_y_m) / g.resolution_m));
  return col >= 0 && row >= 0 && col < g.width && row < g.height;
}

inline double cellCentreX(const GridSnapshot& g, int col) {
  return g.origin_x_m + (col + 0.5) * g.resolution_m;
}
inline double cellCentreY(const GridSnapshot& g, int row) {
  return g.origin_y_m + (row + 0.5) * g.resolution_m;
}

/// True when every voxel of the column at (x, y) in [z_min, z_max) is occupied.
inline bool columnOccupied(const octomap::OcTree& t, double x, double y, double z_min,
                           double z_max) {
  const double r = t.getResolution();
  for (double z = z_min + 0.5 * r; z < z_max; z += r) {
    const octomap::OcTreeNode* n = t.search(x, y, z);
    if (n == nullptr || !t.isNodeOccupied(n)) return false;
  }
  return true;
}

/// True when any voxel of the column at (x, y) in [z_min, z_max) is occupied.
inline bool columnAnyOccupied(const octomap::OcTree& t, double x, double y, double z_min,
                              double z_max) {
  const double r = t.getResolution();
  for (double z = z_min + 0.5 * r; z < z_max; z += r) {
    const octomap::OcTreeNode* n = t.search(x, y, z);
    if (n != nullptr && t.isNodeOccupied(n)) return true;
  }
  return false;
}

/// "" when a and b have the same resolution, node count and leaves (same keys, depths and
/// occupancy), else the first difference.
inline std::string sameTree(const octomap::OcTree& a, const octomap::OcTree& b) {
  if (a.getResolution() != b.getResolution()) return "resolution differs";
  if (a.size() != b.size()) {
    return "node count " + std::to_string(a.size()) + " vs " + std::to_string(b.size());
  }
  std::size_t leaves_a = 0, leaves_b = 0;
  for (auto it = a.begin_leafs(), end = a.end_leafs(); it != end; ++it) {
    ++leaves_a;
    const octomap::OcTreeNode* n = b.search(it.getKey(), it.getDepth());
    if (n == nullptr) return "leaf missing at depth " + std::to_string(it.getDepth());
    if (b.nodeHasChildren(n)) return "leaf of a is an inner node of b";
    if (a.isNodeOccupied(*it) != b.isNodeOccupied(n)) return "occupancy differs";
  }
  for (auto it = b.begin_leafs(), end = b.end_leafs(); it != end; ++it) ++leaves_b;
  if (leaves_a != leaves_b) return "leaf count differs";
  return "";
}

}  // namespace rdogm::test
