// Deterministic synthetic scene of dogm_bench, shared with dogm_state_hash: walls along a
// road, building faces, poles, moving targets, five radars at staggered times, ego driving and
// turning. Same k, same scan.
#pragma once

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <vector>

#include "rdogm/common/types.hpp"

namespace rdogm::dogm::bench {

constexpr double kPiD = 3.14159265358979323846;
constexpr std::int64_t kScanPeriodUs = 70000;  // one cycle: each radar once, about 14 Hz

struct Point {
  double x, y, vx, vy, rcs;
};

/// Deterministic scene: static structure along a road and moving targets, all in the world frame.
class Scene {
 public:
  /// Above 1000 detections per cycle the surfaces are sampled proportionally denser, so that the
  /// scans can hold that many visible points (up to 1000: the same scene).
  Scene(int num_targets, int detections_per_cycle)
      : num_targets_(num_targets),
        dets_per_scan_(std::max(1, detections_per_cycle / 5)),
        step_scale_(1.0 / std::max(1.0, detections_per_cycle / 1000.0)) {
    // Five radars: front long range and four corners (the paper's vehicle).
    const double deg = kPiD / 180.0;
    mounts_[0] = mount(1, 3.6, 0.0, 0.0, 45.0 * deg, 100.0);
    mounts_[1] = mount(2, 3.4, 0.8, 45.0 * deg, 75.0 * deg, 80.0);
    mounts_[2] = mount(3, 3.4, -0.8, -45.0 * deg, 75.0 * deg, 80.0);
    mounts_[3] = mount(4, -0.8, 0.8, 135.0 * deg, 75.0 * deg, 80.0);
    mounts_[4] = mount(5, -0.8, -0.8, -135.0 * deg, 75.0 * deg, 80.0);
  }

  /// Scan k of the sequence: radar k % 5, staggered by a fifth of the cycle.
  RadarScanData scan(long k) const {
    RadarScanData s;
    s.timestamp_us = 1000000 + k * (kScanPeriodUs / 5);
    s.sensor = mounts_[k % 5];
    const double t = static_cast<double>(s.timestamp_us) * 1e-6;
    s.ego = egoAt(t);
    std::vector<Point> pts;
    worldPoints(t, pts);
    // Points in the sensor's FOV and range, then an even deterministic subsample.
    const double c = std::cos(s.ego.yaw_rad), sn = std::sin(s.ego.yaw_rad);
    const double sx = s.ego.x_m + c * s.sensor.x_m - sn * s.sensor.y_m;
    const double sy = s.ego.y_m + sn * s.sensor.x_m + c * s.sensor.y_m;
    const double syaw = s.ego.yaw_rad + s.sensor.yaw_rad;
    std::vector<Detection> vis;
    for (const Point& p : pts) {
      const double lx = p.x - sx, ly = p.y - sy;
      const double r = std::hypot(lx, ly);
      if (r < s.sensor.min_range_m + 0.5 || r > s.sensor.max_range_m - 1.0) continue;
      const double az = std::remainder(std::atan2(ly, lx) - syaw, 2.0 * kPiD);
      if (std::fabs(az) > s.sensor.fov_half_rad) continue;
      Detection d;
      const double dx = p.x - s.ego.x_m, dy = p.y - s.ego.y_m;
      d.x_m = c * dx + sn * dy;
      d.y_m = -sn * dx + c * dy;
      d.range_m = r;
      d.azimuth_rad = az;
      d.range_rate_compensated_mps = (p.vx * lx + p.vy * ly) / r;
      d.range_rate_mps = d.range_rate_compensated_mps;
      d.rcs_dbsm = p.rcs;
      vis.push_back(d);
    }
    const std::size_t want = static_cast<std::size_t>(dets_per_scan_);
    if (vis.size() <= want) {
      s.detections = vis;
    } else {
      // Rotate the phase with k so successive scans see different points of the same surfaces.
      const std::size_t n = vis.size();
      for (std::size_t i = 0; i < want; ++i) {
        s.detections.push_back(vis[(i * n / want + static_cast<std::size_t>(k) * 7) % n]);
      }
    }
    return s;
  }

  static EgoState egoAt(double t) {
    EgoState e;
    // 8 m/s with a slow weave (turning both ways).
    e.x_m = 8.0 * t;
    e.y_m = 3.0 * std::sin(0.15 * t);
    e.yaw_rad = std::atan2(3.0 * 0.15 * std::cos(0.15 * t), 8.0);
    e.vx_mps = 8.0;
    return e;
  }

 private:
  static SensorMount mount(int id, double x, double y, double yaw, double fov_half, double range) {
    SensorMount m;
    m.id = id;
    m.x_m = x;
    m.y_m = y;
    m.yaw_rad = yaw;
    m.fov_half_rad = fov_half;
    m.max_range_m = range;
    m.min_range_m = 0.5;
    return m;
  }

  void segment(std::vector<Point>& out, double x0, double y0, double x1, double y1, double step,
               double vx, double vy, double rcs) const {
    step *= step_scale_;
    const double len = std::hypot(x1 - x0, y1 - y0);
    const int n = std::max(1, static_cast<int>(len / step));
    for (int i = 0; i <= n; ++i) {
      const double a = static_cast<double>(i) / n;
      out.push_back({x0 + a * (x1 - x0), y0 + a * (y1 - y0), vx, vy, rcs});
    }
  }

  void worldPoints(double t, std::vector<Point>& out) const {
    const double ex = 8.0 * t;
    // Walls along the road at y = +-12 m (with gaps every 40 m), building faces further out,
    // poles every 15 m; only what is near the ego.
    const double x0 = std::floor((ex - 120.0) / 40.0) * 40.0;
    for (double x = x0; x < ex + 120.0; x += 40.0) {
      segment(out, x, 12.0, x + 30.0, 12.0, 0.4, 0, 0, 5.0);
      segment(out, x + 5.0, -12.0, x + 35.0, -12.0, 0.4, 0, 0, 5.0);
      segment(out, x + 10.0, 30.0, x + 10.0, 45.0, 0.5, 0, 0, 10.0);
      segment(out, x + 20.0, -28.0, x + 20.0, -40.0, 0.5, 0, 0, 10.0);
    }
    for (double x = std::floor((ex - 120.0) / 15.0) * 15.0; x < ex + 120.0; x += 15.0) {
      out.push_back({x, 9.5, 0, 0, 0.0});
      out.push_back({x + 7.0, -9.5, 0, 0, 0.0});
    }
    // Moving targets: oncoming and same-direction cars in lanes, a few crossing.
    for (int i = 0; i < num_targets_; ++i) {
      const int kind = i % 4;
      const double ph = 37.0 * i;
      double cx = 0, cy = 0, vx = 0, vy = 0;
      if (kind == 0) {  // oncoming
        vx = -10.0;
        cx = ex + 80.0 - std::fmod(18.0 * t + ph, 160.0);
        cy = 4.0 + 0.3 * (i % 3);
      } else if (kind == 1) {  // same direction, slower
        vx = 5.0;
        cx = ex - 60.0 + std::fmod(3.0 * t + ph, 120.0);
        cy = -3.5 - 0.3 * (i % 3);
      } else if (kind == 2) {  // crossing
        vy = (i % 8 < 4) ? 8.0 : -8.0;
        cx = ex + 15.0 + std::fmod(ph, 40.0);
        cy = -40.0 + std::fmod(8.0 * t + ph, 80.0);
        if (vy < 0) cy = -cy;
      } else {  // pedestrians on the pavement
        vx = 1.4;
        cx = ex - 40.0 + std::fmod(ph + 6.6 * t, 80.0);
        cy = (i % 8 < 4) ? 10.5 : -10.5;
      }
      const double hl = kind == 3 ? 0.3 : 2.2, hw = kind == 3 ? 0.3 : 0.9;
      const bool along_y = kind == 2;
      const double ax = along_y ? hw : hl, ay = along_y ? hl : hw;
      const double rcs = kind == 3 ? -5.0 : 8.0;
      segment(out, cx - ax, cy - ay, cx + ax, cy - ay, 0.3, vx, vy, rcs);
      segment(out, cx - ax, cy + ay, cx + ax, cy + ay, 0.3, vx, vy, rcs);
      segment(out, cx - ax, cy - ay, cx - ax, cy + ay, 0.3, vx, vy, rcs);
      segment(out, cx + ax, cy - ay, cx + ax, cy + ay, 0.3, vx, vy, rcs);
    }
  }

  int num_targets_;
  int dets_per_scan_;
  double step_scale_;  ///< sampling step of the surfaces relative to the base scene
  SensorMount mounts_[5];
};

}  // namespace rdogm::dogm::bench
