// A deterministic synthetic street for dogm_wire_bench at the paper's scale: the five radars of
// the paper's vehicle (front ±45° 100 m, four corners ±75° 80 m) scanning in turn every
// `scan_period_s` (a cycle of five scans = 70 ms), about `detections_per_cycle` detections per
// cycle (an even subsample of the visible points), walls with gaps on both sides of the road,
// poles, and moving cars (oncoming, same direction, crossing). The ego drives at 8 m/s with a slow
// weave. Same options → the same scans.
#pragma once

#include <cstddef>
#include <cstdint>
#include <vector>

#include "rdogm/common/types.hpp"

namespace rdogm::wire_bench {

struct SyntheticOptions {
  int detections_per_cycle = 1000;  ///< over the five scans of a cycle
  int moving_targets = 2;
  double scan_period_s = 0.014;
  double ego_speed_mps = 8.0;
  std::uint64_t seed = 1;
};

/// The first `count` scans of the scene, in time order.
std::vector<RadarScanData> syntheticScans(std::size_t count, const SyntheticOptions& options);

}  // namespace rdogm::wire_bench
