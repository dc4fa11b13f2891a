#include "synthetic_scene.hpp"

#include <algorithm>
#include <cmath>
#include <random>

namespace rdogm::wire_bench {

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

/// A reflecting point of the scene in the world frame with its velocity and mean RCS.
struct ScenePoint {
  double x_m, y_m, vx_mps, vy_mps, rcs_dbsm;
};

std::vector<SensorMount> paperSensors() {
  auto mount = [](int id, double x, double y, double yaw_deg, double fov_half_deg, double range) {
    SensorMount m;
    m.id = id;
    m.x_m = x;
    m.y_m = y;
    m.yaw_rad = yaw_deg * kDeg;
    m.fov_half_rad = fov_half_deg * kDeg;
    m.max_range_m = range;
    m.min_range_m = 0.5;
    m.azimuth_std_rad = 1.0 * kDeg;
    m.range_std_m = 0.15;
    m.range_rate_std_mps = 0.1;
    return m;
  };
  return {mount(1, 3.9, 0.0, 0.0, 45.0, 100.0), mount(2, 3.6, 0.8, 45.0, 75.0, 80.0),
          mount(3, 3.6, -0.8, -45.0, 75.0, 80.0), mount(4, -0.9, 0.8, 135.0, 75.0, 80.0),
          mount(5, -0.9, -0.8, -135.0, 75.0, 80.0)};
}

/// Walls 9 m left and right of the road (a 5 m gap every 30 m), poles every 15 m at 6 m, from
/// 100 m behind the start to `length_m` ahead.
std::vector<ScenePoint> staticPoints(double length_m) {
  std::vector<ScenePoint> pts;
  for (double side : {-9.0, 9.0}) {
    for (double x = -100.0; x < length_m; x += 0.3) {
      const double in_block = std::fmod(x + 100.0, 30.0);
      if (in_block < 25.0) pts.push_back({x, side, 0.0, 0.0, -4.0});
    }
    for (double x = -95.0; x < length_m; x += 15.0) pts.push_back({x, side * 6.0 / 9.0, 0, 0, 5.0});
  }
  return pts;
}

/// Position wrapped into [lo, lo + period).
double wrap(double v, double lo, double period) {
  double r = std::fmod(v - lo, period);
  if (r < 0) r += period;
  return lo + r;
}

/// The outline of the moving cars at time t, kept around the ego (x_ego) by wrapping: car k
/// cycles through oncoming (y = 3.5 m, −10 m/s), same direction (y = 0, +11 m/s) and crossing
/// (+8, ±5 m/s) motions.
void movingPoints(int count, double t, double x_ego, std::vector<ScenePoint>& out) {
  for (int k = 0; k < count; ++k) {
    double x = 0, y = 0, vx = 0, vy = 0;
    const double phase = 17.0 * k;
    switch (k % 3) {
      case 0:  // oncoming
        vx = -10.0;
        x = wrap(40.0 + phase + vx * t, x_ego - 40.0, 100.0);
        y = 3.5;
        break;
      case 1:  // same direction, overtaking
        vx = 11.0;
        x = wrap(-20.0 + phase + vx * t, x_ego - 40.0, 100.0);
        y = 0.0;
        break;
      default:  // crossing ahead, drifting with the ego
        vx = 8.0;
        vy = (k % 2 == 0) ? 5.0 : -5.0;
        x = wrap(25.0 + phase + vx * t, x_ego - 10.0, 60.0);
        y = wrap(vy * t + phase, -15.0, 30.0);
        break;
    }
    const double heading = std::atan2(vy, vx);
    const double c = std::cos(heading), s = std::sin(heading);
    const double half_l = 2.25, half_w = 0.9;
    for (double u = -half_l; u <= half_l + 1e-9; u += 0.5) {
      for (double side : {-half_w, half_w}) {
        out.push_back({x + c * u - s * side, y + s * u + c * side, vx, vy, 8.0});
      }
    }
    for (double w = -half_w + 0.45; w < half_w; w += 0.45) {
      for (double end : {-half_l, half_l}) {
        out.push_back({x + c * end - s * w, y + s * end + c * w, vx, vy, 8.0});
      }
    }
  }
}

}  // namespace

std::vector<RadarScanData> syntheticScans(std::size_t count, const SyntheticOptions& o) {
  const std::vector<SensorMount> sensors = paperSensors();
  const double duration_s = static_cast<double>(count) * o.scan_period_s;
  const std::vector<ScenePoint> statics = staticPoints(o.ego_speed_mps * duration_s + 150.0);
  const std::size_t per_scan = static_cast<std::size_t>(
      std::max(1, o.detections_per_cycle / static_cast<int>(sensors.size())));
  std::mt19937_64 rng(o.seed);
  std::normal_distribution<double> normal(0.0, 1.0);

  std::vector<RadarScanData> scans;
  scans.reserve(count);
  EgoState ego;
  ego.vx_mps = o.ego_speed_mps;
  constexpr double kWeaveAmplitudeRad = 0.1, kWeavePeriodS = 20.0;
  const double omega = 2.0 * kPi / kWeavePeriodS;
  std::vector<ScenePoint> moving;
  struct Visible {
    double range, azimuth, rr_raw, rr_comp, rcs;
  };
  std::vector<Visible> visible;
  double t = 0.0;
  for (std::size_t k = 0; k < count; ++k) {
    // Ego: yaw(t) = A sin(ωt), position integrated in 1 ms steps.
    const double t_next = static_cast<double>(k) * o.scan_period_s;
    for (; t < t_next - 1e-12;) {
      const double dt = std::min(0.001, t_next - t);
      ego.x_m += o.ego_speed_mps * std::cos(ego.yaw_rad) * dt;
      ego.y_m += o.ego_speed_mps * std::sin(ego.yaw_rad) * dt;
      t += dt;
      ego.yaw_rad = kWeaveAmplitudeRad * std::sin(omega * t);
    }
    ego.yaw_rate_rps = kWeaveAmplitudeRad * omega * std::cos(omega * t);

    const SensorMount& m = sensors[k % sensors.size()];
    const double cy = std::cos(ego.yaw_rad), sy = std::sin(ego.yaw_rad);
    // Sensor position and velocity in the world (rigid body: v + ω × r).
    const double rx = cy * m.x_m - sy * m.y_m, ry = sy * m.x_m + cy * m.y_m;
    const double sx = ego.x_m + rx, sy_w = ego.y_m + ry;
    const double svx = o.ego_speed_mps * cy - ego.yaw_rate_rps * ry;
    const double svy = o.ego_speed_mps * sy + ego.yaw_rate_rps * rx;
    const double boresight = ego.yaw_rad + m.yaw_rad;

    moving.clear();
    movingPoints(o.moving_targets, t, ego.x_m, moving);
    visible.clear();
    auto look = [&](const ScenePoint& p) {
      const double dx = p.x_m - sx, dy = p.y_m - sy_w;
      if (std::fabs(dx) > m.max_range_m || std::fabs(dy) > m.max_range_m) return;
      const double range = std::hypot(dx, dy);
      if (range < m.min_range_m || range > m.max_range_m) return;
      double az = std::atan2(dy, dx) - boresight;
      az = std::atan2(std::sin(az), std::cos(az));
      if (std::fabs(az) > m.fov_half_rad) return;
      const double ux = dx / range, uy = dy / range;
      visible.push_back({range, az, (p.vx_mps - svx) * ux + (p.vy_mps - svy) * uy,
                         p.vx_mps * ux + p.vy_mps * uy, p.rcs_dbsm});
    };
    for (const ScenePoint& p : statics) look(p);
    for (const ScenePoint& p : moving) look(p);

    RadarScanData scan;
    scan.timestamp_us = 1'000'000'000 + static_cast<std::int64_t>(std::llround(t * 1e6));
    scan.sensor = m;
    scan.ego = ego;
    const std::size_t n = std::min(per_scan, visible.size());
    scan.detections.reserve(n);
    for (std::size_t i = 0; i < n; ++i) {
      const Visible& v = visible[i * visible.size() / n];  // an even subsample
      Detection d;
      d.range_m = v.range + m.range_std_m * normal(rng);
      d.azimuth_rad = v.azimuth + m.azimuth_std_rad * normal(rng);
      const double rr_noise = m.range_rate_std_mps * normal(rng);
      d.range_rate_mps = v.rr_raw + rr_noise;
      d.range_rate_compensated_mps = v.rr_comp + rr_noise;
      d.rcs_dbsm = v.rcs + 3.0 * normal(rng);
      const double a = m.yaw_rad + d.azimuth_rad;
      d.x_m = m.x_m + d.range_m * std::cos(a);
      d.y_m = m.y_m + d.range_m * std::sin(a);
      scan.detections.push_back(d);
    }
    scans.push_back(std::move(scan));
  }
  return scans;
}

}  // namespace rdogm::wire_bench
