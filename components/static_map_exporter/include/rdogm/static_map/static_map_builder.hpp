// StaticMapBuilder: the pure core of the static map exporter (no middleware). Integrates DOGM grid
// snapshots into an OctoMap in the world frame:
//  - a confidently static cell is an occupied hit on the column of voxels above it (height band);
//  - a confidently free cell is a miss on its column, if that column is already in the map (so a
//    parked car that drives away is cleared);
//  - dynamic and unknown cells never touch the map.
//
// Cost. A ring buffer the size of the grid window (world-aligned, indexed by world column modulo
// its size, like grid_map's circular buffer) remembers per world column its current log-odds and
// static streak. A column is written to the OcTree only when the write changes it: saturated
// columns (already clamped in the direction of the observation), unknown/dynamic cells and free
// cells over columns not in the map cost one array access. A new world column (the window moved)
// costs one OcTree search. So the OcTree work per grid grows with the changed cells, never with the
// map size; the per-grid scan is O(grid cells).
#pragma once

#include <octomap/OcTree.h>

#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "rdogm/common/types.hpp"
#include "rdogm/static_map/params.hpp"

namespace rdogm::static_map {

/// What one integrate() call did.
struct IntegrateStats {
  std::uint64_t cells_static = 0;  ///< grid cells classified static
  std::uint64_t cells_free = 0;
  std::uint64_t cells_dynamic = 0;
  std::uint64_t cells_outside = 0;      ///< outside the OcTree's key range (ignored)
  std::uint64_t columns_updated = 0;    ///< columns written to the OcTree ("cells integrated")
  std::uint64_t columns_saturated = 0;  ///< skipped: the write would not change them
  std::uint64_t columns_rate_limited = 0;
  std::uint64_t voxels_updated = 0;

  IntegrateStats& operator+=(const IntegrateStats& o);
};

class StaticMapBuilder {
 public:
  /// Empty map at params.map.resolution_m.
  explicit StaticMapBuilder(const StaticMapParams& params);

  /// Integrates one grid. Returns "" or why the grid was refused (inconsistent sizes, geometry,
  /// non-finite origin); a refused grid changes nothing.
  std::string integrate(const GridSnapshot& grid, IntegrateStats& stats);

  /// Replaces the map with FILE.bt (OctoMap binary). The file's resolution wins over the
  /// configured one; the height band and sensor model stay as configured. Returns "" or the error.
  std::string loadFile(const std::string& path);
  /// The .bt file bytes (header + writeBinaryData), without modifying the tree.
  std::string serializeFile() const;
  /// writeBinaryData() only: what an octomap_msgs/Octomap with binary=true carries.
  std::vector<std::int8_t> binaryData() const;
  /// serializeFile() written atomically (FILE.tmp, fsync, rename). Returns "" or the error.
  std::string saveFile(const std::string& path) const;

  const octomap::OcTree& tree() const { return *tree_; }
  const StaticMapParams& params() const { return params_; }
  double resolution() const { return tree_->getResolution(); }
  /// Incremented whenever a voxel changed (loading counts as a change).
  std::uint64_t version() const { return version_; }
  /// Node count, O(1).
  std::size_t nodes() const { return tree_->size(); }
  /// Memory of the tree in bytes (OctoMap's memoryUsage(); walks the tree: O(map size)).
  std::size_t memoryBytes() const { return tree_->memoryUsage(); }
  /// The OcTree z keys of one column's voxels (first..last, inclusive).
  octomap::key_type columnKeyLow() const { return kz_lo_; }
  octomap::key_type columnKeyHigh() const { return kz_hi_; }

 private:
  enum CellClass : std::uint8_t { kNone = 0, kFree = 1, kDynamic = 2, kStatic = 3 };
  struct ColumnMemo {
    bool valid = false;    ///< slot holds (kx, ky)
    bool in_tree = false;  ///< the column's voxels exist in the OcTree
    octomap::key_type kx = 0, ky = 0;
    float log_odds = 0.0f;  ///< of the column's lowest voxel (all its voxels get the same updates)
    std::int32_t static_streak = 0;
    std::int64_t last_update_us = 0;
    bool ever_updated = false;
    std::uint32_t seq = 0;  ///< last grid that touched the slot this pass
    std::uint8_t pending = kNone;
  };

  void configureTree(double resolution_m);
  void resizeMemo(const GridSnapshot& grid);
  ColumnMemo& slot(octomap::key_type kx, octomap::key_type ky);
  CellClass classify(const GridSnapshot& grid, std::size_t i) const;
  void touch(octomap::key_type kx, octomap::key_type ky, CellClass c);
  void apply(ColumnMemo& m, std::int64_t t_us, IntegrateStats& stats);

  StaticMapParams params_;
  std::unique_ptr<octomap::OcTree> tree_;
  octomap::key_type kz_lo_ = 0, kz_hi_ = 0;
  std::uint64_t version_ = 0;

  // Ring buffer over world columns, sized to the grid window.
  std::vector<ColumnMemo> memo_;
  int memo_w_ = 0, memo_h_ = 0;
  double memo_grid_res_ = 0.0;
  int memo_grid_w_ = 0, memo_grid_h_ = 0;
  std::uint32_t seq_ = 0;
  std::vector<std::uint32_t> touched_;  ///< slots touched by the current grid
};

}  // namespace rdogm::static_map
