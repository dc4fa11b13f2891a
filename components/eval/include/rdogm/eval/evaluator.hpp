// Streaming evaluator: feed scored frames, get paper Tables I and II.
#pragma once

#include <cstddef>
#include <string>
#include <vector>

#include "rdogm/common/percentile.hpp"
#include "rdogm/eval/center_distance_ap.hpp"
#include "rdogm/eval/frame.hpp"
#include "rdogm/eval/metrics.hpp"

namespace rdogm::eval {

struct EvaluatorConfig {
  ApConfig ap;                ///< Table II AP
  double match_gate_m = 2.0;  ///< Table I gate (strict <)
  double operating_point_m =
      2.0;  ///< Table II recall/precision threshold; must be in ap.thresholds_m
};

/// Table I per frame: greedyCentreMatching (class-agnostic, 2 m gate). Table II: CenterDistanceAp;
/// its per-class recall/precision are the AP matching at operating_point_m with all predictions
/// kept (one-to-one within the class, predictions in score order), i.e. the last point of the PR
/// curve. Memory: O(predictions) scalars and one double per cycle time; frames themselves are not
/// kept.
class Evaluator {
 public:
  /// Throws std::invalid_argument when operating_point_m is not one of ap.thresholds_m.
  explicit Evaluator(EvaluatorConfig config = {});

  /// Throws std::invalid_argument on non-finite numbers in the frame.
  void addFrame(const EvalFrame& frame);
  /// One DOGM cycle's wall time, for timing_ms.
  void addCycleTimeMs(double ms);

  std::size_t frames() const { return frames_; }

  /// Tables I and II, frames, sequences, timing. `mode` and `input` are left at their defaults
  /// for the caller to fill.
  Metrics metrics() const;

 private:
  EvaluatorConfig config_;
  CenterDistanceAp ap_;
  std::size_t operating_index_ = 0;
  std::size_t frames_ = 0;
  std::vector<std::string> sequences_;
  std::size_t t1_gt_ = 0, t1_pred_ = 0, t1_matched_ = 0, t1_matched_v_ = 0;
  double t1_sum_dx_ = 0.0, t1_sum_dv_ = 0.0, sum_particles_ = 0.0;
  std::vector<double> cycle_ms_;
};

/// numpy.percentile(values, q) with linear interpolation (rdogm/common/percentile.hpp).
using ::rdogm::percentileLinear;

}  // namespace rdogm::eval
