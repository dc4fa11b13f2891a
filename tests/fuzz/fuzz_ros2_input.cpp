// libFuzzer target: the ROS 2 input of dogm_bridge --ros2-input. The input is one CDR sample
// (encapsulation header first); it is offered, as dogm_bridge's readers would get it, to the
// type support of sensor_msgs/PointCloud2, radar_msgs/RadarScan and nav_msgs/Odometry, and each
// type that accepts the bytes goes through its parser (components/convert ros2_input). Parsed
// radar messages then run through the bridge core (Ros2Input: frame lookup, odometry
// interpolation, scan assembly), the RadarScan message the bridge publishes (toMsg, fromMsg) and
// a DogmFilter update on a small grid. Contract: no crash, no sanitizer report, a refused
// message has a reason and no points, every snapshot valid.
#include <cstddef>
#include <cstdint>
#include <string>
#include <vector>

#include "fuzz_core.hpp"
#include "fuzz_util.hpp"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "radar_msgs/msg/RadarScanPubSubTypes.h"
#include "rdogm/bridge/ros2_input.hpp"
#include "rdogm/convert/convert.hpp"
#include "rdogm/convert/ros2_input.hpp"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"

namespace {

using rdogm::OdometrySample;
using rdogm::RadarPoint;
using rdogm::RadarPointsInfo;
using rdogm::bridge::PendingScan;
namespace convert = rdogm::convert;
namespace fuzz = rdogm::fuzz;

/// A straight drive at 8 m/s through the world origin, sampled at t.
OdometrySample odometryAt(std::int64_t t_us) {
  OdometrySample s;
  s.timestamp_us = t_us;
  s.x_m = 8.0 * static_cast<double>(t_us) * 1e-6;
  s.vx_mps = 8.0;
  s.yaw_rate_rps = 0.02;
  return s;
}

void checkParsed(const std::string& problem, const std::vector<RadarPoint>& points,
                 const char* type) {
  if (!problem.empty() && !points.empty()) {
    fuzz::finding(std::string(type) + " refused (" + problem + ") but points returned");
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  static fuzz::NodeCore core(rdogm::dogm::Mode::kRadarCentric);

  std::vector<PendingScan> radar;
  std::vector<bool> is_cloud;
  std::vector<std::string> problems;
  std::vector<std::size_t> nonfinite;

  sensor_msgs::msg::PointCloud2 cloud;
  if (fuzz::deserializeCdr<sensor_msgs::msg::PointCloud2PubSubType>(data, size, cloud)) {
    PendingScan p;
    RadarPointsInfo info;
    problems.push_back(convert::fromPointCloud2(cloud, p.points, info));
    checkParsed(problems.back(), p.points, "PointCloud2");
    p.timestamp_us = convert::fromRosTime(cloud.header().stamp());
    p.frame_id = cloud.header().frame_id();
    radar.push_back(std::move(p));
    is_cloud.push_back(true);
    nonfinite.push_back(info.nonfinite);
  }
  radar_msgs::msg::RadarScan returns;
  if (fuzz::deserializeCdr<radar_msgs::msg::RadarScanPubSubType>(data, size, returns)) {
    PendingScan p;
    RadarPointsInfo info;
    problems.push_back(convert::fromRadarReturns(returns, p.points, info));
    checkParsed(problems.back(), p.points, "radar_msgs/RadarScan");
    p.timestamp_us = convert::fromRosTime(returns.header().stamp());
    p.frame_id = returns.header().frame_id();
    radar.push_back(std::move(p));
    is_cloud.push_back(false);
    nonfinite.push_back(info.nonfinite);
  }
  std::vector<OdometrySample> odometry;
  nav_msgs::msg::Odometry odo_msg;
  if (fuzz::deserializeCdr<nav_msgs::msg::OdometryPubSubType>(data, size, odo_msg)) {
    OdometrySample s;
    if (convert::fromOdometry(odo_msg, s).empty()) odometry.push_back(s);
  }

  // The bridge core, as the node drives it: odometry around each radar stamp (the fuzzed sample
  // first), the radar messages, then one poll after the odometry wait.
  rdogm::bridge::Ros2Input input(rdogm::bridge::Ros2InputConfig::defaults());
  for (const auto& s : odometry) input.addOdometry(s);
  for (const auto& p : radar) input.addOdometry(odometryAt(p.timestamp_us - 40000));
  for (const auto& p : radar) input.addOdometry(odometryAt(p.timestamp_us + 40000));
  for (std::size_t i = 0; i < radar.size(); ++i) {
    input.addRadar(std::move(radar[i]), is_cloud[i], problems[i], nonfinite[i]);
  }
  std::vector<rdogm::RadarScanData> scans;
  input.poll(1.0, scans);
  input.takePeriod();
  input.takeLastProblem();

  // What travels on rt/radar/scan, and dogm_node's side of it.
  core.reset();
  rdogm_msgs::msg::RadarScan msg;
  for (const auto& scan : scans) {
    convert::toMsg(scan, msg);
    rdogm::RadarScanData back;
    if (convert::fromMsg(msg, back).empty()) core.process(back);
  }
  return 0;
}
