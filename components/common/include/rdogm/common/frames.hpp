// Frame math shared by every component: angle wrapping, vehicle → world, yaw of a quaternion.
// Frames as in types.hpp (REP 103/105). SI units: metres, radians.
#pragma once

#include <cmath>

#include "rdogm/common/types.hpp"

namespace rdogm {

/// Wraps an angle to (-pi, pi]. fmod, not a loop: a huge but finite angle (3.7e228 rad, found by
/// tests/fuzz) must not keep it busy.
inline double wrapPi(double angle_rad) {
  constexpr double kPi = 3.14159265358979323846;
  double a = std::fmod(angle_rad + kPi, 2.0 * kPi);
  if (a <= 0.0) a += 2.0 * kPi;
  return a - kPi;
}

/// Vehicle frame (base_link) → world frame (odom, the dataset's sequence frame) at the ego pose.
inline void vehicleToWorld(const EgoState& ego, double x_vehicle_m, double y_vehicle_m,
                           double& x_world_m, double& y_world_m) {
  const double c = std::cos(ego.yaw_rad);
  const double s = std::sin(ego.yaw_rad);
  x_world_m = ego.x_m + c * x_vehicle_m - s * y_vehicle_m;
  y_world_m = ego.y_m + s * x_vehicle_m + c * y_vehicle_m;
}

/// Yaw (rotation about z) of a quaternion (x, y, z, w); it need not be normalised.
inline double yawFromQuaternion(double x, double y, double z, double w) {
  return std::atan2(2.0 * (w * z + x * y), 1.0 - 2.0 * (y * y + z * z));
}

}  // namespace rdogm
