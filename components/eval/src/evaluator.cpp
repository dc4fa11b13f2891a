#include "rdogm/eval/evaluator.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>

#include "rdogm/eval/matching.hpp"

namespace rdogm::eval {

namespace {

double ratio(double num, double den) { return den > 0.0 ? num / den : 0.0; }

}  // namespace

Evaluator::Evaluator(EvaluatorConfig config) : config_(std::move(config)), ap_(config_.ap) {
  const auto& th = config_.ap.thresholds_m;
  const auto it = std::find(th.begin(), th.end(), config_.operating_point_m);
  if (it == th.end()) {
    throw std::invalid_argument("Evaluator: operating_point_m must be one of the AP thresholds");
  }
  operating_index_ = static_cast<std::size_t>(it - th.begin());
}

void Evaluator::addFrame(const EvalFrame& frame) {
  if (!std::isfinite(frame.num_particles)) {
    throw std::invalid_argument("Evaluator: non-finite particle count");
  }
  for (const auto& p : frame.predictions) {
    if (!std::isfinite(p.vx_mps) || !std::isfinite(p.vy_mps)) {
      throw std::invalid_argument("Evaluator: non-finite prediction velocity");
    }
  }
  for (const auto& g : frame.gt) {
    if (g.velocity_known && (!std::isfinite(g.vx_mps) || !std::isfinite(g.vy_mps))) {
      throw std::invalid_argument("Evaluator: non-finite ground-truth velocity");
    }
  }
  ap_.addFrame(frame.gt, frame.predictions);  // validates centres and scores

  const auto matches = greedyCentreMatching(frame.gt, frame.predictions, config_.match_gate_m);
  t1_gt_ += frame.gt.size();
  t1_pred_ += frame.predictions.size();
  t1_matched_ += matches.size();
  for (const auto& m : matches) {
    t1_sum_dx_ += m.distance_m;
    const auto& g = frame.gt[m.gt];
    if (!g.velocity_known) continue;
    const auto& p = frame.predictions[m.pred];
    t1_sum_dv_ += std::hypot(p.vx_mps - g.vx_mps, p.vy_mps - g.vy_mps);
    ++t1_matched_v_;
  }
  sum_particles_ += frame.num_particles;
  ++frames_;
  if (std::find(sequences_.begin(), sequences_.end(), frame.sequence) == sequences_.end()) {
    sequences_.push_back(frame.sequence);
  }
}

void Evaluator::addCycleTimeMs(double ms) {
  if (std::isfinite(ms)) cycle_ms_.push_back(ms);
}

Metrics Evaluator::metrics() const {
  Metrics m;
  m.sequences = sequences_;
  m.frames = static_cast<std::int64_t>(frames_);

  auto& t1 = m.table1;
  t1.num_gt = t1_gt_;
  t1.num_predictions = t1_pred_;
  t1.num_matched = t1_matched_;
  t1.num_matched_with_velocity = t1_matched_v_;
  t1.recall = ratio(static_cast<double>(t1_matched_), static_cast<double>(t1_gt_));
  t1.precision = ratio(static_cast<double>(t1_matched_), static_cast<double>(t1_pred_));
  t1.dx_m = ratio(t1_sum_dx_, static_cast<double>(t1_matched_));
  t1.dv_mps = ratio(t1_sum_dv_, static_cast<double>(t1_matched_v_));
  t1.mean_particles = ratio(sum_particles_, static_cast<double>(frames_));

  auto& t2 = m.table2;
  t2.thresholds_m = config_.ap.thresholds_m;
  t2.operating_point_m = config_.operating_point_m;
  std::size_t sum_tp = 0, sum_gt = 0, sum_pred = 0;
  double sum_ap = 0.0;
  for (int ci = 0; ci < kNumObjectClasses; ++ci) {
    const auto c = static_cast<ObjectClass>(ci);
    auto& per_t = t2.ap_per_threshold[ci];
    per_t.clear();
    double s = 0.0;
    for (std::size_t t = 0; t < config_.ap.thresholds_m.size(); ++t) {
      per_t.push_back(ap_.ap(c, t));
      s += per_t.back();
    }
    t2.ap[ci] = s / static_cast<double>(per_t.size());
    sum_ap += t2.ap[ci];
    t2.num_gt[ci] = ap_.numGt(c);
    t2.num_predictions[ci] = ap_.numPredictions(c);
    t2.num_true_positives[ci] = ap_.truePositives(c, operating_index_);
    t2.recall[ci] =
        ratio(static_cast<double>(t2.num_true_positives[ci]), static_cast<double>(t2.num_gt[ci]));
    t2.precision[ci] = ratio(static_cast<double>(t2.num_true_positives[ci]),
                             static_cast<double>(t2.num_predictions[ci]));
    sum_tp += t2.num_true_positives[ci];
    sum_gt += t2.num_gt[ci];
    sum_pred += t2.num_predictions[ci];
  }
  t2.map = sum_ap / kNumObjectClasses;
  t2.recall_all = ratio(static_cast<double>(sum_tp), static_cast<double>(sum_gt));
  t2.precision_all = ratio(static_cast<double>(sum_tp), static_cast<double>(sum_pred));

  m.timing_ms.cycle_median_ms = percentileLinear(cycle_ms_, 50.0);
  m.timing_ms.cycle_p99_ms = percentileLinear(cycle_ms_, 99.0);
  return m;
}

}  // namespace rdogm::eval
