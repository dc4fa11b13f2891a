// Golden tests of the RadarScenes transforms against five real rows of sequence_1.
#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/geometry.hpp"

namespace rs = rdogm::radarscenes;

namespace {

struct RealRow {
  std::int64_t timestamp_us;
  int sensor_id;
  double range_sc, azimuth_sc, rcs, vr, vr_compensated, x_cc, y_cc, x_seq, y_seq;
};

const std::string kRealRowsCsv =
    std::string(RDOGM_SHARED_DIR) + "/data/radarscenes_sequence1_first5.csv";

std::vector<RealRow> loadRealRows() {
  std::ifstream in(kRealRowsCsv);
  std::vector<RealRow> rows;
  std::string line;
  std::getline(in, line);  // header
  while (std::getline(in, line)) {
    std::stringstream ss(line);
    std::string f[14];
    for (auto& s : f) std::getline(ss, s, ',');
    rows.push_back({std::stoll(f[0]), std::stoi(f[1]), std::stod(f[2]), std::stod(f[3]),
                    std::stod(f[4]), std::stod(f[5]), std::stod(f[6]), std::stod(f[7]),
                    std::stod(f[8]), std::stod(f[9]), std::stod(f[10])});
  }
  return rows;
}

// The real RadarScenes mountings (format notes, sensors.json).
std::map<int, rdogm::SensorMount> realMounts() {
  std::map<int, rdogm::SensorMount> m;
  const double v[4][3] = {{3.663, -0.873, -1.48418552},
                          {3.86, -0.70, -0.436185662},
                          {3.86, 0.70, 0.436},
                          {3.663, 0.873, 1.484}};
  for (int i = 0; i < 4; ++i) {
    rdogm::SensorMount s;
    s.id = i + 1;
    s.x_m = v[i][0];
    s.y_m = v[i][1];
    s.yaw_rad = v[i][2];
    m[s.id] = s;
  }
  return m;
}

}  // namespace

TEST(RadarScenesGolden, SensorToCarReproducesRealRowsTo1e5) {
  if (!std::ifstream(kRealRowsCsv)) GTEST_SKIP() << "no " << kRealRowsCsv << " (the shared data)";
  const auto rows = loadRealRows();
  ASSERT_EQ(rows.size(), 5u);
  const auto mounts = realMounts();
  for (const auto& r : rows) {
    double x = 0, y = 0;
    rs::sensorToCar(mounts.at(r.sensor_id), r.range_sc, r.azimuth_sc, x, y);
    EXPECT_NEAR(x, r.x_cc, 1e-5) << "timestamp " << r.timestamp_us;
    EXPECT_NEAR(y, r.y_cc, 1e-5) << "timestamp " << r.timestamp_us;
  }
}

TEST(RadarScenesGolden, RealSensorsJsonValuesAreTheDocumentedMountings) {
  // The mountings the simulator's radarscenes set uses are the documented ones.
  const auto mounts = realMounts();
  EXPECT_NEAR(mounts.at(1).yaw_rad, -85.04 * M_PI / 180.0, 1e-3);
  EXPECT_NEAR(mounts.at(4).yaw_rad, 85.03 * M_PI / 180.0, 1e-3);
}

// The stored vr_compensated of the real rows is explained by the format-notes formula with one ego
// speed and yaw rate (odometry is not part of the five rows, so fit both): residuals stay at the
// level of the time offset between the two scans (< 1 cm/s).
TEST(RadarScenesGolden, VrCompensatedFormulaExplainsRealRows) {
  if (!std::ifstream(kRealRowsCsv)) GTEST_SKIP() << "no " << kRealRowsCsv << " (the shared data)";
  const auto rows = loadRealRows();
  const auto mounts = realMounts();
  // Least squares over (vx, w): vr_comp - vr = vx·cos(a) + w·(mx·sin(a) − my·cos(a)).
  double s00 = 0, s01 = 0, s11 = 0, t0 = 0, t1 = 0;
  for (const auto& r : rows) {
    const auto& m = mounts.at(r.sensor_id);
    const double a = r.azimuth_sc + m.yaw_rad;
    const double c0 = std::cos(a), c1 = m.x_m * std::sin(a) - m.y_m * std::cos(a);
    const double b = r.vr_compensated - r.vr;
    s00 += c0 * c0;
    s01 += c0 * c1;
    s11 += c1 * c1;
    t0 += c0 * b;
    t1 += c1 * b;
  }
  const double det = s00 * s11 - s01 * s01;
  const double vx = (t0 * s11 - s01 * t1) / det;
  const double w = (s00 * t1 - s01 * t0) / det;
  EXPECT_NEAR(vx, 10.05, 0.05);
  EXPECT_LT(std::fabs(w), 0.05);
  rdogm::EgoState ego;
  ego.vx_mps = vx;
  ego.yaw_rate_rps = w;
  for (const auto& r : rows) {
    const double comp = rs::compensateRangeRate(mounts.at(r.sensor_id), ego, r.vr, r.azimuth_sc);
    EXPECT_NEAR(comp, r.vr_compensated, 0.01) << "timestamp " << r.timestamp_us;
  }
}

TEST(RadarScenesGolden, StaticPointCompensatesToZero) {
  // A static world point seen from a moving, turning ego: raw vr = −u·v_sensor; compensated 0.
  rdogm::SensorMount m;
  m.x_m = 3.86;
  m.y_m = -0.7;
  m.yaw_rad = -0.436;
  rdogm::EgoState ego;
  ego.vx_mps = 7.0;
  ego.yaw_rate_rps = 0.3;
  const double az = 0.4;
  const double a = az + m.yaw_rad;
  const double vsx = ego.vx_mps - ego.yaw_rate_rps * m.y_m, vsy = ego.yaw_rate_rps * m.x_m;
  const double vr = -(vsx * std::cos(a) + vsy * std::sin(a));
  EXPECT_NEAR(rs::compensateRangeRate(m, ego, vr, az), 0.0, 1e-12);
  EXPECT_NEAR(rs::uncompensateRangeRate(m, ego, 0.0, az), vr, 1e-12);
}

TEST(RadarScenesGolden, CarSequenceTransformsAreInverse) {
  rdogm::EgoState ego;
  ego.x_m = -172.3;
  ego.y_m = -226.6;
  ego.yaw_rad = 2.9;
  double xs = 0, ys = 0, xc = 0, yc = 0;
  rdogm::vehicleToWorld(ego, 5.35, -2.12, xs, ys);
  rs::sequenceToCar(ego, xs, ys, xc, yc);
  EXPECT_NEAR(xc, 5.35, 1e-9);
  EXPECT_NEAR(yc, -2.12, 1e-9);
}

TEST(RadarScenesGolden, EgoInterpolationIsLinearAndUnwrapsYaw) {
  std::vector<rs::OdometrySample> odo = {{1000, 0.0, 0.0, 3.10, 2.0, 0.1},
                                         {2000, 1.0, 2.0, -3.10, 4.0, 0.3}};
  const auto e = rs::interpolateEgo(odo, 1500);
  EXPECT_NEAR(e.x_m, 0.5, 1e-12);
  EXPECT_NEAR(e.y_m, 1.0, 1e-12);
  EXPECT_NEAR(std::fabs(e.yaw_rad), M_PI, 1e-9);  // halfway across ±π, not through 0
  EXPECT_NEAR(e.vx_mps, 3.0, 1e-12);
  EXPECT_NEAR(e.yaw_rate_rps, 0.2, 1e-12);
  EXPECT_NEAR(rs::interpolateEgo(odo, 0).x_m, 0.0, 1e-12);     // held before
  EXPECT_NEAR(rs::interpolateEgo(odo, 5000).x_m, 1.0, 1e-12);  // held after
  EXPECT_EQ(rs::closestOdometryIndex(odo, 1400), 0u);
  EXPECT_EQ(rs::closestOdometryIndex(odo, 1600), 1u);
}

TEST(RadarScenesGolden, ReaderDefaultsConfigIsTheRadarScenesCoverage) {
  const auto o =
      rs::ReaderOptions::fromYaml(std::string(RDOGM_CONFIG_DIR) + "/sim/radarscenes_reader.yaml");
  EXPECT_NEAR(o.coverage_defaults.fov_half_rad, 1.2217, 1e-4);
  EXPECT_DOUBLE_EQ(o.coverage_defaults.max_range_m, 100.0);
  EXPECT_EQ(o.decimate, 1);
}
