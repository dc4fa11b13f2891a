// One-to-one matching of predictions to ground truth by centre distance (paper Table I).
#pragma once

#include <cstddef>
#include <vector>

#include "rdogm/common/types.hpp"
#include "rdogm/eval/frame.hpp"

namespace rdogm::eval {

struct CentreMatch {
  std::size_t gt = 0;    ///< index into the ground-truth vector
  std::size_t pred = 0;  ///< index into the prediction vector
  double distance_m = 0.0;
};

/// Greedy matching over all (gt, prediction) pairs with centre distance strictly below gate_m,
/// taken in ascending distance (ties: lower gt index, then lower prediction index), each gt and
/// prediction used at most once. Class-agnostic. Result sorted as taken.
std::vector<CentreMatch> greedyCentreMatching(const std::vector<GtObject>& gt,
                                              const std::vector<ObjectState>& predictions,
                                              double gate_m);

}  // namespace rdogm::eval
