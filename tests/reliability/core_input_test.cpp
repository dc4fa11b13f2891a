// Bad input to the DOGM core that no other suite pins: duplicate timestamps (two radars stamped
// alike, or one scan delivered twice) and a scan whose detections all carry the same RCS.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "rdogm/dogm/dogm_filter.hpp"

namespace {

using rdogm::dogm::DogmFilter;
using rdogm::dogm::DogmParams;
using rdogm::dogm::UpdateStatus;

rdogm::RadarScanData wallScan(std::int64_t t_us, int sensor_id, double rcs_step) {
  rdogm::RadarScanData s;
  s.timestamp_us = t_us;
  s.sensor.id = sensor_id;
  s.sensor.x_m = 3.9;
  s.sensor.fov_half_rad = 0.8;
  s.sensor.max_range_m = 80.0;
  for (int k = 0; k < 20; ++k) {  // a wall 20 m ahead of the sensor
    rdogm::Detection d;
    d.x_m = 23.9;
    d.y_m = -5.0 + 0.5 * k;
    d.range_m = std::hypot(20.0, d.y_m);
    d.azimuth_rad = std::atan2(d.y_m, 20.0);
    d.rcs_dbsm = 10.0 + rcs_step * k;
    s.detections.push_back(d);
  }
  return s;
}

std::string gridProblem(const DogmFilter& f) {
  rdogm::GridSnapshot g;
  f.snapshot(g);
  for (std::size_t i = 0; i < g.p_unknown.size(); ++i) {
    const double sum = g.p_unknown[i] + g.p_free[i] + g.p_static[i] + g.p_dynamic[i];
    for (float v : {g.p_unknown[i], g.p_free[i], g.p_static[i], g.p_dynamic[i]}) {
      if (!(v >= 0.0f && v <= 1.0f)) return "cell " + std::to_string(i) + " out of [0, 1]";
    }
    if (std::fabs(sum - 1.0) > 1e-3)
      return "cell " + std::to_string(i) + " sum " + std::to_string(sum);
  }
  return g.p_unknown.empty() ? "empty snapshot" : "";
}

TEST(CoreBadInput, DuplicateTimestampIsUsedWithZeroDtAndKeepsTheGridValid) {
  DogmFilter f(DogmParams::defaults(), 3);
  ASSERT_EQ(f.update(wallScan(1000000, 1, 0.5)).status, UpdateStatus::kOk);
  // A second radar stamped at the same instant, then the same scan delivered twice.
  const auto r2 = f.update(wallScan(1000000, 2, 0.5));
  EXPECT_EQ(r2.status, UpdateStatus::kOk) << r2.message;
  EXPECT_EQ(r2.dt_s, 0.0);
  const auto r3 = f.update(wallScan(1000000, 2, 0.5));
  EXPECT_EQ(r3.status, UpdateStatus::kOk) << r3.message;
  EXPECT_EQ(r3.dt_s, 0.0);
  EXPECT_EQ(f.lastTimestampUs(), 1000000);
  EXPECT_EQ(gridProblem(f), "");
  // Time goes on normally afterwards.
  const auto r4 = f.update(wallScan(1050000, 1, 0.5));
  EXPECT_EQ(r4.status, UpdateStatus::kOk);
  EXPECT_DOUBLE_EQ(r4.dt_s, 0.05);
  EXPECT_EQ(gridProblem(f), "");
}

TEST(CoreBadInput, ScanWithAllRcsEqualIsUsedLikeAnyOtherAndTheWallBecomesOccupied) {
  DogmFilter equal(DogmParams::defaults(), 3);
  for (int k = 0; k < 5; ++k) {
    const auto r = equal.update(wallScan(1000000 + 50000 * k, 1, 0.0));
    ASSERT_EQ(r.status, UpdateStatus::kOk) << r.message;
    EXPECT_EQ(r.detections_used, 20u);
    EXPECT_EQ(r.detections_rejected, 0u);
  }
  EXPECT_EQ(gridProblem(equal), "");
  const int c = equal.geometry().cellIndex(23.95, 0.05);
  ASSERT_GE(c, 0);
  const auto& cells = equal.cells();
  EXPECT_GT(cells.p_static[c] + cells.p_dynamic[c], 0.5f)
      << "equal RCS weighs every detection fully (weight 1), the wall is occupied";
}

}  // namespace
