// Bad input to the DOGM core that no other suite pins: duplicate timestamps (two radars stamped
// alike, or one scan delivered twice), a scan whose detections all carry the same RCS, and the
// inputs tests/fuzz found (docs/reliability.md, "Fuzzing").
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

rdogm::SensorMount mount(int id, double x_m, double y_m, double yaw_rad) {
  rdogm::SensorMount m;
  m.id = id;
  m.x_m = x_m;
  m.y_m = y_m;
  m.yaw_rad = yaw_rad;
  return m;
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

// tests/fuzz fuzz_radar_scan, timeout-2c266ef9: a RadarScan whose ego yaw is 3.686e228 rad
// (finite, so fromMsg passes it). The FOV inverse sensor model wrapped the sensor yaw with a
// subtract-2-pi loop that never ended. The update must end, as an empty scan, with a valid grid,
// and so must the next one 50 ms later.
TEST(CoreBadInput, HugeFiniteEgoYawIsWrappedAndTheUpdateEnds) {
  rdogm::RadarScanData s;
  s.timestamp_us = 100022342;
  s.sensor = mount(3, 3.6, -0.8, -0.7853981633974483);
  s.sensor.fov_half_rad = 1.3089969389957472;
  s.sensor.min_range_m = 0.3;
  s.sensor.max_range_m = 70.0;
  s.ego.x_m = 250.02745224246001;
  s.ego.y_m = -119.98077773288853;
  s.ego.yaw_rad = 3.6860993165733396e+228;
  s.ego.vx_mps = 1.35571894189e-312;
  s.ego.yaw_rate_rps = 1.357414182533e-312;
  DogmFilter f(DogmParams::defaults(), 1);
  EXPECT_EQ(f.update(s).status, UpdateStatus::kEmptyScan);
  EXPECT_EQ(gridProblem(f), "");
  s.timestamp_us += 50000;
  s.detections.push_back(wallScan(0, 3, 0.0).detections[0]);
  EXPECT_EQ(f.update(s).status, UpdateStatus::kOk);
  EXPECT_EQ(gridProblem(f), "");
}

// tests/fuzz fuzz_radar_scan, crash-ec7ba4ec (HSBOF-RS, ray-casting ISM): a sensor mounted
// 2.8e172 m from the vehicle. The ray caster converted the sensor's world position to an int cell
// index before checking it lies in the grid (undefined behaviour, reported by UBSan in
// build-asan and build-fuzz). Likewise a detection whose position is far from what its range
// says. Both must leave the update well defined and the grid valid.
TEST(CoreBadInput, FarSensorOrDetectionInRayCastModeDoesNotOverflowTheCellIndex) {
  DogmParams p = DogmParams::defaults();
  p.applyMode(rdogm::dogm::Mode::kHsbofRs);
  DogmFilter f(p, 1);
  rdogm::RadarScanData s;
  s.timestamp_us = 100010569;
  s.sensor = mount(2, -2.814908645074262e+172, -7.952617507603973e-192, 0.7853981633974483);
  s.sensor.fov_half_rad = 1.3089969389957472;
  s.sensor.min_range_m = 0.3;
  s.sensor.max_range_m = 70.0;
  s.sensor.range_std_m = 1.318041150745077e+158;
  s.sensor.range_rate_std_mps = 1.2731975563e-314;
  s.ego.x_m = -7.621641903041043e-295;
  s.ego.y_m = 2.913592912244994e+160;
  s.ego.yaw_rad = -7.795470010268092e-259;
  // The recorded ego lies beyond grid.max_ego_coordinate_m: skipped. The far sensor alone, with
  // the ego at home, still takes the ray caster through the overflowing conversion.
  EXPECT_EQ(f.update(s).status, UpdateStatus::kSkippedInvalid);
  s.ego.y_m = 0.0;
  EXPECT_NE(f.update(s).status, UpdateStatus::kSkippedInvalid);
  EXPECT_EQ(gridProblem(f), "");

  DogmFilter g(p, 1);
  rdogm::RadarScanData near = wallScan(1000000, 1, 0.5);
  near.detections[3].x_m = 1e200;  // range still says 20 m
  near.detections[4].y_m = -1e200;
  EXPECT_EQ(g.update(near).status, UpdateStatus::kOk);
  EXPECT_EQ(gridProblem(g), "");
}

// tests/fuzz fuzz_radar_scan, crash-4aab0c34 (radar-centric, FOV ISM): azimuth_std 6.1e247 rad
// and range_std 1.5e171 m, finite and >= 0 so the core accepts them. The angular footprint was
// converted to an int sector index before being clamped to the FOV (undefined behaviour, UBSan).
TEST(CoreBadInput, HugeAzimuthStdDoesNotOverflowTheFovSectorIndex) {
  DogmFilter f(DogmParams::defaults(), 1);
  rdogm::RadarScanData s;
  s.timestamp_us = 100022342;
  s.sensor = mount(3, 3.6, -0.8, -0.7853981633974483);
  s.sensor.fov_half_rad = 1.3089969389957472;
  s.sensor.min_range_m = 0.3;
  s.sensor.max_range_m = 6.989001509089888e+228;
  s.sensor.azimuth_std_rad = 6.082719493755485e+247;
  s.sensor.range_std_m = 1.4730776391705403e+171;
  s.sensor.range_rate_std_mps = 3.0744660990895622e+25;
  s.ego.x_m = 250.0;
  s.ego.y_m = -119.98077773288703;
  s.ego.yaw_rad = 0.6108652381980155;
  s.ego.vx_mps = 1.5;
  s.detections.push_back({3.302525758743286, -3.828575849533081, 3.043149948120117,
                          -0.8833065629005432, 0.04727241024374962, -0.09935570508241653,
                          12.470157623291016});
  EXPECT_EQ(f.update(s).status, UpdateStatus::kOk);
  EXPECT_EQ(gridProblem(f), "");
}

// tests/fuzz fuzz_radar_scan, crash-3f512f71 (radar-centric): the ego at x = -6.858e305 m
// (finite, so fromMsg passes it). The grid followed it; 750 particles of one cell there summed
// to -inf in the object extractor's cell mean, and HDBSCAN* threw on the non-finite point (which
// shuts dogm_node down). Such a pose is skipped (grid.max_ego_coordinate_m, 1e8 m:
// beyond every Earth-fixed frame), the state untouched; at 9.9e7 m the filter still works.
TEST(CoreBadInput, EgoFarBeyondAnyEarthFrameIsSkippedAndTheFilterGoesOn) {
  DogmFilter f(DogmParams::defaults(), 1);
  EXPECT_DOUBLE_EQ(DogmParams::defaults().grid.max_ego_coordinate_m, 1.0e8);
  rdogm::RadarScanData s = wallScan(100000010569, 2, 0.0);
  s.ego.x_m = -6.8580113117389627e+305;
  s.ego.y_m = -2522.5000052565006;
  s.ego.yaw_rad = 0.61086523819801553;
  s.ego.vx_mps = 1.5;
  for (const double x : {-6.8580113117389627e+305, 1.0000001e8}) {
    s.ego.x_m = x;
    const auto r = f.update(s);
    EXPECT_EQ(r.status, UpdateStatus::kSkippedInvalid) << x;
    EXPECT_NE(r.message.find("grid.max_ego_coordinate_m"), std::string::npos) << r.message;
    EXPECT_EQ(r.num_particles, 0u);
    s.timestamp_us += 50000;
  }
  s.ego.x_m = -2.5;
  s.ego.y_m = 1.0000001e8;
  EXPECT_EQ(f.update(s).status, UpdateStatus::kSkippedInvalid);
  // Nothing was used: the first accepted scan initialises the filter (a time jump would reset).
  s.ego.x_m = -9.9e7;
  s.ego.y_m = -2522.5;
  EXPECT_EQ(f.update(s).status, UpdateStatus::kOk);
  EXPECT_EQ(gridProblem(f), "");
  // The wall 20 m ahead of the sensor is occupied there, as it is near the origin.
  rdogm::GridSnapshot g;
  f.snapshot(g);
  const double c = std::cos(s.ego.yaw_rad), sn = std::sin(s.ego.yaw_rad);
  const double wx = s.ego.x_m + 23.9 * c, wy = s.ego.y_m + 23.9 * sn;
  const int col = static_cast<int>(std::floor((wx - g.origin_x_m) / g.resolution_m));
  const int row = static_cast<int>(std::floor((wy - g.origin_y_m) / g.resolution_m));
  ASSERT_GE(col, 0);
  ASSERT_LT(col, g.width);
  ASSERT_GE(row, 0);
  ASSERT_LT(row, g.height);
  const std::size_t i = static_cast<std::size_t>(row) * g.width + col;
  EXPECT_GT(g.p_static[i] + g.p_dynamic[i], 0.2f);
}

}  // namespace
