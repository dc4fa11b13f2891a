// Plain input of the ROS 2 radar path: radar points and ego samples as the message converters
// (rdogm/convert/ros2_input.hpp) produce them and the bridge core (rdogm/bridge/ros2_input.hpp)
// assembles into scans. No message type. SI units: metres, seconds, m/s, radians.
#pragma once

#include <cstddef>
#include <cstdint>
#include <string>

namespace rdogm {

/// The vehicle frame's name (REP 105).
inline constexpr const char* kVehicleFrame = "base_link";

/// One radar point in the frame of the message (header.frame_id): sensor or base_link.
struct RadarPoint {
  double x_m = 0.0;
  double y_m = 0.0;
  double z_m = 0.0;
  double range_rate_mps = 0.0;  ///< along the line of sight, as the driver gives it
  double rcs_dbsm = 0.0;        ///< 0 for every point when the message has no RCS field
};

/// What a parser produced besides the points.
struct RadarPointsInfo {
  std::string range_rate_field;  ///< the field name that was used
  std::string rcs_field;         ///< empty: no RCS field, equal weights
  std::size_t nonfinite = 0;     ///< points skipped for NaN/inf in a used field
};

/// One ego sample (from nav_msgs/Odometry: pose in header.frame_id (odom), twist in
/// child_frame_id (base_link, REP 105): vx = twist.linear.x, yaw rate = twist.angular.z, yaw from
/// the quaternion).
struct OdometrySample {
  std::int64_t timestamp_us = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double vx_mps = 0.0;
  double yaw_rate_rps = 0.0;
};

}  // namespace rdogm
