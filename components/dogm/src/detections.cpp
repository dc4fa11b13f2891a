#include "rdogm/dogm/detections.hpp"

#include <algorithm>
#include <cmath>

namespace rdogm::dogm {

SensorPose sensorWorldPose(const EgoState& ego, const SensorMount& mount) {
  SensorPose p;
  vehicleToWorld(ego, mount.x_m, mount.y_m, p.x_m, p.y_m);
  p.yaw_rad = ego.yaw_rad + mount.yaw_rad;
  return p;
}

void DetectionSet::clear() {
  x_m.clear();
  y_m.clear();
  range_m.clear();
  azimuth_rad.clear();
  vr_mps.clear();
  rcs_dbsm.clear();
  rcs_norm.clear();
}

void DetectionSet::reserve(std::size_t n) {
  x_m.reserve(n);
  y_m.reserve(n);
  range_m.reserve(n);
  azimuth_rad.reserve(n);
  vr_mps.reserve(n);
  rcs_dbsm.reserve(n);
  rcs_norm.reserve(n);
}

void DetectionSet::push(double x, double y, float range, float az, float vr, float rcs) {
  x_m.push_back(x);
  y_m.push_back(y);
  range_m.push_back(range);
  azimuth_rad.push_back(az);
  vr_mps.push_back(vr);
  rcs_dbsm.push_back(rcs);
  rcs_norm.push_back(1.0f);
}

void DetectionIndex::build(const DetectionSet& dets, double x0_m, double y0_m, double extent_m,
                           double bucket_m) {
  dets_ = &dets;
  x0_ = x0_m;
  y0_ = y0_m;
  bucket_ = bucket_m;
  inv_bucket_ = 1.0 / bucket_m;
  nb_ = std::max(1, static_cast<int>(std::ceil(extent_m / bucket_m)));
  const std::size_t nbuckets = static_cast<std::size_t>(nb_) * nb_;
  start_.assign(nbuckets + 1, 0);
  const std::size_t n = dets.size();
  bucket_of_.resize(n);
  order_.resize(n);
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t b =
        static_cast<std::uint32_t>(bucketY(dets.y_m[i]) * nb_ + bucketX(dets.x_m[i]));
    bucket_of_[i] = b;
    ++start_[b + 1];
  }
  for (std::size_t b = 0; b < nbuckets; ++b) start_[b + 1] += start_[b];
  // place (stable) using the bucket_of_ array as a running cursor copy
  for (std::size_t i = 0; i < n; ++i) {
    const std::uint32_t b = bucket_of_[i];
    order_[start_[b]++] = static_cast<std::uint32_t>(i);
  }
  // restore starts (they were advanced to the ends)
  for (std::size_t b = nbuckets; b > 0; --b) start_[b] = start_[b - 1];
  start_[0] = 0;
}

int DetectionIndex::nearest(double x_m, double y_m, double max_dist_m, double& dist_m) const {
  int best = -1;
  double best_d = std::numeric_limits<double>::infinity();
  forEachWithin(x_m, y_m, max_dist_m, [&](int i, double d) {
    if (d < best_d) {
      best_d = d;
      best = i;
    }
  });
  dist_m = best_d;
  return best;
}

}  // namespace rdogm::dogm
