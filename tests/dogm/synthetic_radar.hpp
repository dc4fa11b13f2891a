// A simple synthetic radar for the DOGM tests: points on walls and box outlines, with range rates
// computed from the relative velocity.
#pragma once

#include <cmath>
#include <vector>

#include "rdogm/common/types.hpp"

namespace rdogm::dogm::testing {

inline SensorMount frontRadar(int id = 1, double yaw_rad = 0.0) {
  SensorMount m;
  m.id = id;
  m.x_m = 0.0;
  m.y_m = 0.0;
  m.yaw_rad = yaw_rad;
  m.fov_half_rad = 70.0 * 3.14159265358979323846 / 180.0;
  m.max_range_m = 100.0;
  m.min_range_m = 0.5;
  m.azimuth_std_rad = 0.0175;
  m.range_std_m = 0.15;
  m.range_rate_std_mps = 0.1;
  return m;
}

inline EgoState ego(double x, double y, double yaw) {
  EgoState e;
  e.x_m = x;
  e.y_m = y;
  e.yaw_rad = yaw;
  return e;
}

/// A detection of the world point (xw, yw) moving with (vx, vy), seen by `m` on `e` (static ego:
/// the compensated range rate is the radial part of the target's world velocity).
inline Detection detect(const EgoState& e, const SensorMount& m, double xw, double yw, double vx,
                        double vy, double rcs = 10.0) {
  const double c = std::cos(e.yaw_rad), s = std::sin(e.yaw_rad);
  const double dx = xw - e.x_m, dy = yw - e.y_m;
  Detection d;
  d.x_m = c * dx + s * dy;  // world -> vehicle
  d.y_m = -s * dx + c * dy;
  const double sx = e.x_m + c * m.x_m - s * m.y_m;
  const double sy = e.y_m + s * m.x_m + c * m.y_m;
  const double lx = xw - sx, ly = yw - sy;
  const double r = std::hypot(lx, ly);
  d.range_m = r;
  d.azimuth_rad = std::atan2(d.y_m - m.y_m, d.x_m - m.x_m) - m.yaw_rad;
  d.range_rate_compensated_mps = (vx * lx + vy * ly) / r;
  d.range_rate_mps = d.range_rate_compensated_mps;
  d.rcs_dbsm = rcs;
  return d;
}

/// Points every `step_m` on the segment (x0, y0) - (x1, y1).
inline std::vector<Detection> segment(const EgoState& e, const SensorMount& m, double x0, double y0,
                                      double x1, double y1, double step_m, double vx = 0.0,
                                      double vy = 0.0, double rcs = 10.0) {
  std::vector<Detection> out;
  const double len = std::hypot(x1 - x0, y1 - y0);
  const int n = std::max(1, static_cast<int>(std::floor(len / step_m)));
  for (int i = 0; i <= n; ++i) {
    const double t = static_cast<double>(i) / n;
    out.push_back(detect(e, m, x0 + t * (x1 - x0), y0 + t * (y1 - y0), vx, vy, rcs));
  }
  return out;
}

inline RadarScanData scan(std::int64_t t_us, const SensorMount& m, const EgoState& e,
                          std::vector<Detection> dets) {
  RadarScanData s;
  s.timestamp_us = t_us;
  s.sensor = m;
  s.ego = e;
  s.detections = std::move(dets);
  return s;
}

inline void append(std::vector<Detection>& a, const std::vector<Detection>& b) {
  a.insert(a.end(), b.begin(), b.end());
}

}  // namespace rdogm::dogm::testing
