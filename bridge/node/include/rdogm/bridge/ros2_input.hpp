// The core of dogm_bridge --ros2-input, without DDS: sensor mountings by frame_id
// (config/sensors.yaml), the odometry buffer (ego pose and velocity interpolated at a scan's
// stamp), and the assembly of a RadarScanData from the points of one ROS 2 radar message
// (mounting, vehicle-frame positions, raw and ego-compensated range rate). The node only wires
// DDS readers and the writer to this. SI units.
#pragma once

#include <cstdint>
#include <deque>
#include <map>
#include <string>
#include <vector>

#include "rdogm/common/radar_input.hpp"
#include "rdogm/common/types.hpp"

namespace rdogm::bridge {

/// How a driver's range rate is to be read.
enum class RangeRateKind { kRaw, kCompensated };

/// One radar of config/sensors.yaml: its mounting, coverage and noise, and its range-rate kind.
struct Ros2Sensor {
  SensorMount mount;
  RangeRateKind range_rate = RangeRateKind::kRaw;
};

/// config/sensors.yaml: the radars keyed by frame_id, the mounting used for clouds already in
/// base_link, and the timing bounds of the ROS 2 input.
struct Ros2InputConfig {
  std::map<std::string, Ros2Sensor> sensors;  ///< key: frame_id, e.g. "radar_1"
  Ros2Sensor base_link;                       ///< clouds with frame_id "base_link"
  double max_scan_age_s = 0.5;                ///< older than the newest odometry by more: dropped
  double odometry_wait_s = 0.3;               ///< wall time a scan newer than all odometry may wait
  double max_extrapolation_s = 0.05;   ///< after the wait, extrapolate at most this far, else drop
  double odometry_history_s = 5.0;     ///< odometry kept for interpolation
  std::size_t max_pending_scans = 50;  ///< scans waiting for odometry; beyond: oldest dropped

  /// The RadarScenes mountings (radar_1..radar_4, ±70°, 100 m), raw range rate.
  static Ros2InputConfig defaults();
  /// Reads a YAML file (keys as config/sensors.yaml); missing keys keep defaults(), except that a
  /// `sensors` map replaces the default sensors. Throws std::runtime_error naming the file and key.
  static Ros2InputConfig fromYamlFile(const std::string& path);
  /// Throws std::runtime_error for a non-positive bound or a non-finite mounting.
  void validate() const;
  /// The sensor of a frame_id, "base_link" included; nullptr when unknown.
  const Ros2Sensor* find(const std::string& frame_id) const;
};

/// Ego samples of nav_msgs/Odometry, in time order, interpolated at scan stamps.
class OdometryBuffer {
 public:
  explicit OdometryBuffer(double history_s = 5.0)
      : history_us_(static_cast<std::int64_t>(history_s * 1e6)) {}

  /// Appends a sample; false (and nothing changes) when it is not later than the newest one.
  bool push(const OdometrySample& sample);
  bool empty() const { return samples_.empty(); }
  std::size_t size() const { return samples_.size(); }
  std::int64_t newestUs() const { return samples_.back().timestamp_us; }
  std::int64_t oldestUs() const { return samples_.front().timestamp_us; }

  /// Ego state at t: linear between the bracketing samples (yaw along the shorter arc, wrapped);
  /// before the first sample the first, after the newest the newest pose moved on at its constant
  /// speed and yaw rate (extrapolation). Requires !empty().
  EgoState at(std::int64_t t_us) const;

 private:
  std::int64_t history_us_;
  std::deque<OdometrySample> samples_;
};

/// Counters of the ROS 2 input (one log period or the whole run).
struct Ros2InputCounters {
  std::uint64_t clouds = 0, returns = 0, odometry = 0;  ///< messages received
  std::uint64_t published = 0;
  std::uint64_t refused = 0;           ///< radar messages the parser refused
  std::uint64_t unknown_frame = 0;     ///< frame_id not in config/sensors.yaml
  std::uint64_t too_old = 0;           ///< older than the newest odometry by more than the bound
  std::uint64_t no_odometry = 0;       ///< no odometry covered the scan in time
  std::uint64_t extrapolated = 0;      ///< published with an extrapolated ego state
  std::uint64_t overflow = 0;          ///< pending scans dropped because the queue was full
  std::uint64_t odometry_refused = 0;  ///< non-finite or not later than the previous one
  std::uint64_t nonfinite_points = 0;

  void add(const Ros2InputCounters& o);
  std::string summary() const;
};

/// A radar message reduced to points, waiting for the odometry that covers its stamp.
struct PendingScan {
  std::int64_t timestamp_us = 0;
  std::string frame_id;
  std::vector<RadarPoint> points;
  double received_s = 0.0;  ///< wall (steady) clock time of arrival, seconds
};

/// Builds a scan from points in the sensor frame (frame_id radar_<id>) or in base_link.
/// Sensor frame: planar range/azimuth from x, y; the range rate is divided by cos(elevation) (a
/// target moving in the ground plane); vehicle position x = mx + r·cos(az + yaw), y likewise.
/// base_link: range/azimuth relative to the base_link mounting. The other range rate follows
/// from vr_compensated = vr + (vx − ω·my)·cos(az + yaw) + ω·mx·sin(az + yaw).
void assembleScan(const Ros2Sensor& sensor, bool points_in_vehicle_frame,
                  const std::vector<RadarPoint>& points, std::int64_t timestamp_us,
                  const EgoState& ego, RadarScanData& scan);

/// The ROS 2 input state machine: radar messages and odometry in (any thread, under the caller's
/// lock), scans out in arrival order once odometry covers them.
class Ros2Input {
 public:
  explicit Ros2Input(Ros2InputConfig config);

  void addOdometry(const OdometrySample& sample);
  /// A parsed radar message; `problem` non-empty when the parser refused it. A leading '/' of
  /// the frame_id is ignored.
  void addRadar(PendingScan scan, bool is_cloud, const std::string& problem,
                std::size_t nonfinite_points);
  /// Moves every scan that can be decided now into `out` (built) or into a drop counter.
  void poll(double now_s, std::vector<RadarScanData>& out);

  /// Counters since the last call (and added to the totals).
  Ros2InputCounters takePeriod();
  const Ros2InputCounters& totals() const { return totals_; }
  /// The last refusal or drop reason (for the once-per-period log line), then cleared.
  std::string takeLastProblem();
  const Ros2InputConfig& config() const { return config_; }

 private:
  Ros2InputConfig config_;
  OdometryBuffer odometry_;
  std::deque<PendingScan> pending_;
  Ros2InputCounters period_, totals_;
  std::string last_problem_;
};

}  // namespace rdogm::bridge
