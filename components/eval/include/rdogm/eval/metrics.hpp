// The numbers of one evaluation run: what metrics.json holds, plus counts for the report.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "rdogm/common/types.hpp"

namespace rdogm::eval {

/// Paper Table I (class-agnostic). Fractions in [0, 1]; 0 where undefined (no gt / no predictions /
/// no matches).
struct TableOne {
  double dx_m = 0.0;            ///< mean centre distance of matched pairs
  double dv_mps = 0.0;          ///< mean ‖v_pred − v_gt‖ of matched pairs (gt velocity known)
  double recall = 0.0;          ///< matched / counted gt, pooled over frames
  double precision = 0.0;       ///< matched / predictions, pooled over frames
  double mean_particles = 0.0;  ///< mean over frames of the particle count
  // Counts (not in metrics.json; for the report and tests).
  std::size_t num_gt = 0;
  std::size_t num_predictions = 0;
  std::size_t num_matched = 0;
  std::size_t num_matched_with_velocity = 0;
};

/// Paper Table II. Arrays are indexed by static_cast<int>(ObjectClass).
struct TableTwo {
  std::array<double, kNumObjectClasses> ap{};         ///< mean over the thresholds
  double map = 0.0;                                   ///< mean over the five classes
  std::array<double, kNumObjectClasses> recall{};     ///< at the operating point (2 m)
  std::array<double, kNumObjectClasses> precision{};  ///< at the operating point (2 m)
  double recall_all = 0.0;                            ///< pooled over classes: Σ TP / Σ gt
  double precision_all = 0.0;  ///< pooled over classes: Σ TP / Σ predictions
  // Detail (not in metrics.json).
  std::vector<double> thresholds_m;                                     ///< as ApConfig
  std::array<std::vector<double>, kNumObjectClasses> ap_per_threshold;  ///< [class][threshold]
  std::array<std::size_t, kNumObjectClasses> num_gt{};
  std::array<std::size_t, kNumObjectClasses> num_predictions{};
  std::array<std::size_t, kNumObjectClasses> num_true_positives{};  ///< at the operating point
  double operating_point_m = 2.0;
};

struct Timing {
  double cycle_median_ms = 0.0;
  double cycle_p99_ms = 0.0;
};

/// What the dataset reader consumed and skipped (filled by the tool).
struct InputStats {
  std::uint64_t scans = 0;
  std::uint64_t detections = 0;
  std::uint64_t skipped_nonfinite = 0;
  std::uint64_t skipped_unknown_sensor = 0;
  std::uint64_t skipped_empty_scan = 0;
  std::uint64_t skipped_time_backwards = 0;
  std::uint64_t skipped_decimated = 0;
};

struct Metrics {
  std::string mode = "radar_centric";  ///< radar_centric | hsbof_rs | predictions (tool's choice)
  std::vector<std::string> sequences;  ///< in order of first appearance
  std::int64_t frames = 0;
  TableOne table1;
  TableTwo table2;
  Timing timing_ms;
  InputStats input;
};

}  // namespace rdogm::eval
