#include "rdogm/eval/center_distance_ap.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>
#include <stdexcept>

namespace rdogm::eval {

namespace {

// numpy.interp(r, rec, prec, right=0) for one r, as the notes spell it out.
double interpPrecision(double r, const std::vector<double>& rec, const std::vector<double>& prec) {
  const std::size_t n = rec.size();
  if (r < rec.front()) return prec.front();
  if (r > rec.back()) return 0.0;
  // j = the last index with rec[j] <= r.
  const auto it = std::upper_bound(rec.begin(), rec.end(), r);
  const std::size_t j = static_cast<std::size_t>(it - rec.begin()) - 1;
  if (j == n - 1 || rec[j] == r) return prec[j];
  const double slope = (prec[j + 1] - prec[j]) / (rec[j + 1] - rec[j]);
  return slope * (r - rec[j]) + prec[j];
}

}  // namespace

double apFromCurve(const std::vector<double>& recall, const std::vector<double>& precision,
                   double min_recall, double min_precision) {
  if (recall.size() != precision.size()) {
    throw std::invalid_argument("apFromCurve: recall and precision differ in length");
  }
  if (recall.empty()) return 0.0;
  constexpr int kPoints = 101;
  const int first = static_cast<int>(std::lround(100.0 * min_recall)) + 1;
  double sum = 0.0;
  int count = 0;
  for (int k = first; k < kPoints; ++k) {
    const double r = static_cast<double>(k) / 100.0;
    sum += std::max(interpPrecision(r, recall, precision) - min_precision, 0.0);
    ++count;
  }
  if (count == 0) return 0.0;
  return (sum / count) / (1.0 - min_precision);
}

CenterDistanceAp::CenterDistanceAp(ApConfig config) : config_(std::move(config)) {
  if (config_.thresholds_m.empty() || config_.thresholds_m.size() > 32) {
    throw std::invalid_argument("CenterDistanceAp: need 1..32 thresholds");
  }
}

void CenterDistanceAp::addFrame(const std::vector<GtObject>& gt,
                                const std::vector<ObjectState>& predictions) {
  for (const auto& p : predictions) {
    if (!std::isfinite(p.score) || !std::isfinite(p.x_m) || !std::isfinite(p.y_m)) {
      throw std::invalid_argument("CenterDistanceAp: non-finite prediction score or centre");
    }
  }
  for (const auto& g : gt) {
    if (!std::isfinite(g.x_m) || !std::isfinite(g.y_m)) {
      throw std::invalid_argument("CenterDistanceAp: non-finite ground-truth centre");
    }
    ++npos_[idx(g.cls)];
  }
  const std::uint64_t base = next_index_;
  next_index_ += predictions.size();

  const std::size_t nt = config_.thresholds_m.size();
  std::vector<std::size_t> order;
  std::vector<std::size_t> gt_of_class;
  std::vector<char> taken;
  for (int ci = 0; ci < kNumObjectClasses; ++ci) {
    const auto c = static_cast<ObjectClass>(ci);
    order.clear();
    for (std::size_t i = 0; i < predictions.size(); ++i) {
      if (predictions[i].cls == c) order.push_back(i);
    }
    if (order.empty()) continue;
    // Global order restricted to this frame: score descending, larger original index first.
    std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
      if (predictions[a].score != predictions[b].score) {
        return predictions[a].score > predictions[b].score;
      }
      return a > b;
    });
    gt_of_class.clear();
    for (std::size_t g = 0; g < gt.size(); ++g) {
      if (gt[g].cls == c) gt_of_class.push_back(g);
    }
    std::vector<std::uint32_t> masks(order.size(), 0u);
    for (std::size_t t = 0; t < nt; ++t) {
      const double d_th = config_.thresholds_m[t];
      taken.assign(gt_of_class.size(), 0);
      for (std::size_t k = 0; k < order.size(); ++k) {
        const auto& p = predictions[order[k]];
        double min_dist = std::numeric_limits<double>::infinity();
        std::size_t best = gt_of_class.size();
        for (std::size_t m = 0; m < gt_of_class.size(); ++m) {
          if (taken[m]) continue;
          const auto& g = gt[gt_of_class[m]];
          const double d = std::hypot(g.x_m - p.x_m, g.y_m - p.y_m);
          if (d < min_dist) {
            min_dist = d;
            best = m;
          }
        }
        if (best < gt_of_class.size() && min_dist < d_th) {
          taken[best] = 1;
          masks[k] |= (1u << t);
        }
      }
    }
    for (std::size_t k = 0; k < order.size(); ++k) {
      preds_[ci].push_back(Scored{predictions[order[k]].score, base + order[k], masks[k]});
    }
  }
}

double CenterDistanceAp::ap(ObjectClass c, std::size_t threshold_index) const {
  if (threshold_index >= config_.thresholds_m.size()) {
    throw std::out_of_range("CenterDistanceAp::ap: threshold index");
  }
  const std::size_t npos = npos_[idx(c)];
  if (npos == 0) return 0.0;
  std::vector<Scored> sorted = preds_[idx(c)];
  std::sort(sorted.begin(), sorted.end(), [](const Scored& a, const Scored& b) {
    if (a.score != b.score) return a.score > b.score;
    return a.index > b.index;
  });
  std::vector<double> rec, prec;
  rec.reserve(sorted.size());
  prec.reserve(sorted.size());
  double tp = 0.0, fp = 0.0;
  const std::uint32_t bit = 1u << threshold_index;
  for (const auto& s : sorted) {
    if (s.tp_mask & bit) {
      tp += 1.0;
    } else {
      fp += 1.0;
    }
    prec.push_back(tp / (tp + fp));
    rec.push_back(tp / static_cast<double>(npos));
  }
  if (tp == 0.0) return 0.0;
  return apFromCurve(rec, prec, config_.min_recall, config_.min_precision);
}

double CenterDistanceAp::classAp(ObjectClass c) const {
  double sum = 0.0;
  for (std::size_t t = 0; t < config_.thresholds_m.size(); ++t) sum += ap(c, t);
  return sum / static_cast<double>(config_.thresholds_m.size());
}

double CenterDistanceAp::meanAp() const {
  double sum = 0.0;
  for (int ci = 0; ci < kNumObjectClasses; ++ci) sum += classAp(static_cast<ObjectClass>(ci));
  return sum / kNumObjectClasses;
}

std::size_t CenterDistanceAp::truePositives(ObjectClass c, std::size_t threshold_index) const {
  if (threshold_index >= config_.thresholds_m.size()) {
    throw std::out_of_range("CenterDistanceAp::truePositives: threshold index");
  }
  const std::uint32_t bit = 1u << threshold_index;
  std::size_t n = 0;
  for (const auto& s : preds_[idx(c)]) n += (s.tp_mask & bit) ? 1 : 0;
  return n;
}

}  // namespace rdogm::eval
