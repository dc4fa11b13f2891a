// The detections of one scan in the world frame (eq. 4: x_map, y_map, v_r, rcs) and a bucket index
// over them for nearest-detection queries (eqs. 5 and 16).
#pragma once

#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "rdogm/common/frames.hpp"
#include "rdogm/common/types.hpp"

namespace rdogm::dogm {

/// World pose of one radar at the scan time.
struct SensorPose {
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
};

SensorPose sensorWorldPose(const EgoState& ego, const SensorMount& mount);

/// Eq. 4 for every detection of a scan, structure of arrays, world frame.
struct DetectionSet {
  std::vector<double> x_m, y_m;    ///< world position
  std::vector<float> range_m;      ///< from the sensor's world position
  std::vector<float> azimuth_rad;  ///< in the sensor frame
  std::vector<float> vr_mps;       ///< ego-motion compensated range rate
  std::vector<float> rcs_dbsm;
  std::vector<float> rcs_norm;  ///< eq. 11 (1 when RCS weighting is off)

  std::size_t size() const { return x_m.size(); }
  void clear();
  void reserve(std::size_t n);
  void push(double x, double y, float range, float az, float vr, float rcs);
};

/// Uniform buckets over a square region; detections outside it go to the border buckets, so every
/// query stays exact (clamping only adds candidates).
class DetectionIndex {
 public:
  /// Buckets of side `bucket_m` over [x0, x0 + extent] x [y0, y0 + extent].
  void build(const DetectionSet& dets, double x0_m, double y0_m, double extent_m, double bucket_m);
  /// Index of the nearest detection within max_dist_m (or -1); its distance in dist_m.
  int nearest(double x_m, double y_m, double max_dist_m, double& dist_m) const;
  /// Calls fn(index, distance_m) for every detection within radius_m.
  template <typename Fn>
  void forEachWithin(double x_m, double y_m, double radius_m, Fn&& fn) const;

 private:
  int bucketX(double x) const;
  int bucketY(double y) const;
  const DetectionSet* dets_ = nullptr;
  double x0_ = 0.0, y0_ = 0.0, bucket_ = 1.0, inv_bucket_ = 1.0;
  int nb_ = 0;
  std::vector<std::uint32_t> start_;  ///< nb_*nb_ + 1 prefix sums
  std::vector<std::uint32_t> order_;  ///< detection indices sorted by bucket
  std::vector<std::uint32_t> bucket_of_;
};

// ---- inline implementations ----
inline int DetectionIndex::bucketX(double x) const {
  const double t = (x - x0_) * inv_bucket_;  // clamped first, so truncation equals floor
  return t <= 0.0 ? 0 : (t >= nb_ ? nb_ - 1 : static_cast<int>(t));
}
inline int DetectionIndex::bucketY(double y) const {
  const double t = (y - y0_) * inv_bucket_;
  return t <= 0.0 ? 0 : (t >= nb_ ? nb_ - 1 : static_cast<int>(t));
}

template <typename Fn>
void DetectionIndex::forEachWithin(double x_m, double y_m, double radius_m, Fn&& fn) const {
  if (!dets_ || dets_->size() == 0) return;
  const int bx0 = bucketX(x_m - radius_m), bx1 = bucketX(x_m + radius_m);
  const int by0 = bucketY(y_m - radius_m), by1 = bucketY(y_m + radius_m);
  const double r2 = radius_m * radius_m;
  for (int by = by0; by <= by1; ++by) {
    for (int bx = bx0; bx <= bx1; ++bx) {
      const int b = by * nb_ + bx;
      for (std::uint32_t k = start_[b]; k < start_[b + 1]; ++k) {
        const std::uint32_t i = order_[k];
        const double dx = dets_->x_m[i] - x_m;
        const double dy = dets_->y_m[i] - y_m;
        const double d2 = dx * dx + dy * dy;
        if (d2 <= r2) fn(static_cast<int>(i), std::sqrt(d2));
      }
    }
  }
}

}  // namespace rdogm::dogm
