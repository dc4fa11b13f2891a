// ROS 2 input converters: the messages ROS 2 radar drivers and localisation publish, turned into
// plain points and ego samples. One place for this message family (sensor_msgs/PointCloud2,
// radar_msgs/RadarScan, nav_msgs/Odometry); the bridge core assembles scans from the results.
// SI units: metres, seconds, m/s, radians.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nav_msgs/msg/Odometry.h"
#include "radar_msgs/msg/RadarScan.h"
#include "sensor_msgs/msg/PointCloud2.h"

namespace rdogm::convert {

inline constexpr const char* kVehicleFrame = "base_link";

/// Field names ROS 2 radar drivers use for the range rate (smartmicro: radial_speed), in the
/// order they are looked up.
inline constexpr const char* kRangeRateFieldNames[] = {"radial_speed", "doppler", "velocity", "v_r",
                                                       "range_rate"};
/// Field names used for the reflectivity; without one every point has the same weight.
inline constexpr const char* kRcsFieldNames[] = {"rcs", "power", "amplitude"};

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

/// Parses a sensor_msgs/PointCloud2: any field order, point_step, row_step, datatype
/// (INT8..FLOAT64, first element of a field with count > 1) and is_bigendian. Required: x, y and a
/// range-rate field (kRangeRateFieldNames); z and RCS (kRcsFieldNames) are optional. Names are
/// matched case-insensitively. Points with non-finite values are skipped and counted.
/// Returns an empty string, or one line saying why the whole cloud is refused (naming the fields
/// it has when a required one is missing); `points` is then empty.
std::string fromPointCloud2(const sensor_msgs::msg::PointCloud2& msg,
                            std::vector<RadarPoint>& points, RadarPointsInfo& info);

/// radar_msgs/RadarScan returns (range, azimuth, elevation: spherical, in the message's frame) →
/// points; range_rate = doppler_velocity, rcs = amplitude. Non-finite returns are skipped.
std::string fromRadarReturns(const radar_msgs::msg::RadarScan& msg, std::vector<RadarPoint>& points,
                             RadarPointsInfo& info);

/// One ego sample of nav_msgs/Odometry: pose in header.frame_id (odom), twist in child_frame_id
/// (base_link, REP 105): vx = twist.linear.x, yaw rate = twist.angular.z, yaw from the quaternion.
struct OdometrySample {
  std::int64_t timestamp_us = 0;
  double x_m = 0.0;
  double y_m = 0.0;
  double yaw_rad = 0.0;
  double vx_mps = 0.0;
  double yaw_rate_rps = 0.0;
};

/// Returns an empty string, or why the message is refused (non-finite values, zero quaternion).
std::string fromOdometry(const nav_msgs::msg::Odometry& msg, OdometrySample& sample);

/// Yaw (rotation about z) of a quaternion; the quaternion need not be normalised.
double yawFromQuaternion(double x, double y, double z, double w);

}  // namespace rdogm::convert
