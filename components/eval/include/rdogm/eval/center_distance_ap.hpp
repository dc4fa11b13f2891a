// nuScenes detection AP with centre-distance matching (../shared/docs/nuscenes_ap.md), streaming.
#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <vector>

#include "rdogm/common/types.hpp"
#include "rdogm/eval/frame.hpp"

namespace rdogm::eval {

struct ApConfig {
  std::vector<double> thresholds_m{0.5, 1.0, 2.0,
                                   4.0};  ///< centre-distance thresholds (at most 32)
  double min_recall = 0.1;
  double min_precision = 0.1;
};

/// Steps 5–6 of the notes: resamples the precision/recall curve at the 101 recall points k/100 as
/// numpy.interp(r, rec, prec, right=0) (no monotone envelope), keeps the points above min_recall,
/// subtracts min_precision (clipped at 0) and normalises by 1 − min_precision.
/// `recall` must be non-decreasing; an empty curve gives 0.
double apFromCurve(const std::vector<double>& recall, const std::vector<double>& precision,
                   double min_recall = 0.1, double min_precision = 0.1);

/// Accumulates frames and computes, per class and threshold, the centre-distance AP.
///
/// Per frame and class, the frame's predictions are matched in the global sort order (score
/// descending, ties: larger original index first; the original index is the order in which
/// predictions were added over all frames). Matching only involves ground truth of the same frame,
/// so a prediction's TP/FP outcome is fixed when its frame is added; only (score, index, TP flags)
/// are kept, O(predictions) memory.
class CenterDistanceAp {
 public:
  explicit CenterDistanceAp(ApConfig config = {});

  /// `gt`: the counted ground truth of the frame; `predictions`: all predictions of the frame.
  /// Throws std::invalid_argument on a non-finite score or position.
  void addFrame(const std::vector<GtObject>& gt, const std::vector<ObjectState>& predictions);

  const ApConfig& config() const { return config_; }
  /// AP of class c at thresholds_m[threshold_index].
  double ap(ObjectClass c, std::size_t threshold_index) const;
  /// Mean over the thresholds.
  double classAp(ObjectClass c) const;
  /// Mean of classAp over the five classes.
  double meanAp() const;

  std::size_t numGt(ObjectClass c) const { return npos_[idx(c)]; }
  std::size_t numPredictions(ObjectClass c) const { return preds_[idx(c)].size(); }
  /// True positives of class c at thresholds_m[threshold_index] with all predictions kept.
  std::size_t truePositives(ObjectClass c, std::size_t threshold_index) const;

 private:
  struct Scored {
    double score;
    std::uint64_t index;
    std::uint32_t tp_mask;  ///< bit t: true positive at thresholds_m[t]
  };
  static std::size_t idx(ObjectClass c) { return static_cast<std::size_t>(c); }

  ApConfig config_;
  std::array<std::vector<Scored>, kNumObjectClasses> preds_;
  std::array<std::size_t, kNumObjectClasses> npos_{};
  std::uint64_t next_index_ = 0;
};

}  // namespace rdogm::eval
