// ROS 2 input converters: the messages ROS 2 radar drivers and localisation publish, turned into
// plain points and ego samples (rdogm/common/radar_input.hpp). One place for this message family
// (sensor_msgs/PointCloud2, radar_msgs/RadarScan, nav_msgs/Odometry); the bridge core assembles
// scans from the results.
// SI units: metres, seconds, m/s, radians.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "nav_msgs/msg/Odometry.h"
#include "radar_msgs/msg/RadarScan.h"
#include "rdogm/common/radar_input.hpp"
#include "sensor_msgs/msg/PointCloud2.h"

namespace rdogm::convert {

/// Field names ROS 2 radar drivers use for the range rate (smartmicro: radial_speed), in the
/// order they are looked up.
inline constexpr const char* kRangeRateFieldNames[] = {"radial_speed", "doppler", "velocity", "v_r",
                                                       "range_rate"};
/// Field names used for the reflectivity; without one every point has the same weight.
inline constexpr const char* kRcsFieldNames[] = {"rcs", "power", "amplitude"};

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

/// Returns an empty string, or why the message is refused (non-finite values, zero quaternion).
std::string fromOdometry(const nav_msgs::msg::Odometry& msg, OdometrySample& sample);

}  // namespace rdogm::convert
