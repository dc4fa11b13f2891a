#include "rdogm/radarscenes/geometry.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>

namespace rdogm::radarscenes {

void sensorToCar(const SensorMount& mount, double range_m, double azimuth_sc_rad, double& x_cc_m,
                 double& y_cc_m) {
  const double a = azimuth_sc_rad + mount.yaw_rad;
  x_cc_m = mount.x_m + range_m * std::cos(a);
  y_cc_m = mount.y_m + range_m * std::sin(a);
}

void sequenceToCar(const EgoState& ego, double x_seq_m, double y_seq_m, double& x_cc_m,
                   double& y_cc_m) {
  const double c = std::cos(ego.yaw_rad);
  const double s = std::sin(ego.yaw_rad);
  const double dx = x_seq_m - ego.x_m;
  const double dy = y_seq_m - ego.y_m;
  x_cc_m = c * dx + s * dy;
  y_cc_m = -s * dx + c * dy;
}

double compensateRangeRate(const SensorMount& mount, const EgoState& ego, double vr_mps,
                           double azimuth_sc_rad) {
  const double az_car = azimuth_sc_rad + mount.yaw_rad;
  const double w = ego.yaw_rate_rps;
  return vr_mps + (ego.vx_mps - w * mount.y_m) * std::cos(az_car) +
         w * mount.x_m * std::sin(az_car);
}

double uncompensateRangeRate(const SensorMount& mount, const EgoState& ego,
                             double vr_compensated_mps, double azimuth_sc_rad) {
  return vr_compensated_mps - (compensateRangeRate(mount, ego, 0.0, azimuth_sc_rad));
}

static EgoState toEgo(const OdometrySample& s) {
  EgoState e;
  e.x_m = s.x_seq_m;
  e.y_m = s.y_seq_m;
  e.yaw_rad = s.yaw_seq_rad;
  e.vx_mps = s.vx_mps;
  e.yaw_rate_rps = s.yaw_rate_rps;
  return e;
}

namespace {

/// to − from in microseconds for to >= from, exact over the whole int64 range (the signed
/// difference overflows for timestamps far apart, as a corrupt file can have; tests/fuzz).
double elapsedUs(std::int64_t from, std::int64_t to) {
  return static_cast<double>(static_cast<std::uint64_t>(to) - static_cast<std::uint64_t>(from));
}

}  // namespace

EgoState interpolateEgo(const std::vector<OdometrySample>& odometry, std::int64_t timestamp_us) {
  if (odometry.empty()) return EgoState{};
  if (timestamp_us <= odometry.front().timestamp_us) return toEgo(odometry.front());
  if (timestamp_us >= odometry.back().timestamp_us) return toEgo(odometry.back());
  const auto it =
      std::upper_bound(odometry.begin(), odometry.end(), timestamp_us,
                       [](std::int64_t t, const OdometrySample& s) { return t < s.timestamp_us; });
  const OdometrySample& b = *it;
  const OdometrySample& a = *(it - 1);
  const double f =
      elapsedUs(a.timestamp_us, timestamp_us) / elapsedUs(a.timestamp_us, b.timestamp_us);
  EgoState e;
  e.x_m = a.x_seq_m + f * (b.x_seq_m - a.x_seq_m);
  e.y_m = a.y_seq_m + f * (b.y_seq_m - a.y_seq_m);
  e.yaw_rad = rdogm::wrapPi(a.yaw_seq_rad + f * rdogm::wrapPi(b.yaw_seq_rad - a.yaw_seq_rad));
  e.vx_mps = a.vx_mps + f * (b.vx_mps - a.vx_mps);
  e.yaw_rate_rps = a.yaw_rate_rps + f * (b.yaw_rate_rps - a.yaw_rate_rps);
  return e;
}

std::size_t closestOdometryIndex(const std::vector<OdometrySample>& odometry,
                                 std::int64_t timestamp_us) {
  if (odometry.empty()) return 0;
  const auto it =
      std::lower_bound(odometry.begin(), odometry.end(), timestamp_us,
                       [](const OdometrySample& s, std::int64_t t) { return s.timestamp_us < t; });
  if (it == odometry.begin()) return 0;
  if (it == odometry.end()) return odometry.size() - 1;
  const std::size_t hi = static_cast<std::size_t>(it - odometry.begin());
  const std::size_t lo = hi - 1;
  return elapsedUs(odometry[lo].timestamp_us, timestamp_us) <=
                 elapsedUs(timestamp_us, odometry[hi].timestamp_us)
             ? lo
             : hi;
}

}  // namespace rdogm::radarscenes
