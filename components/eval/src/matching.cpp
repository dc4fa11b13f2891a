#include "rdogm/eval/matching.hpp"

#include <algorithm>
#include <cmath>
#include <tuple>

namespace rdogm::eval {

std::vector<CentreMatch> greedyCentreMatching(const std::vector<GtObject>& gt,
                                              const std::vector<ObjectState>& predictions,
                                              double gate_m) {
  std::vector<CentreMatch> pairs;
  for (std::size_t g = 0; g < gt.size(); ++g) {
    for (std::size_t p = 0; p < predictions.size(); ++p) {
      const double d = std::hypot(gt[g].x_m - predictions[p].x_m, gt[g].y_m - predictions[p].y_m);
      if (d < gate_m) pairs.push_back(CentreMatch{g, p, d});
    }
  }
  std::sort(pairs.begin(), pairs.end(), [](const CentreMatch& a, const CentreMatch& b) {
    return std::tie(a.distance_m, a.gt, a.pred) < std::tie(b.distance_m, b.gt, b.pred);
  });
  std::vector<char> gt_used(gt.size(), 0), pred_used(predictions.size(), 0);
  std::vector<CentreMatch> matches;
  for (const auto& m : pairs) {
    if (gt_used[m.gt] || pred_used[m.pred]) continue;
    gt_used[m.gt] = 1;
    pred_used[m.pred] = 1;
    matches.push_back(m);
  }
  return matches;
}

}  // namespace rdogm::eval
