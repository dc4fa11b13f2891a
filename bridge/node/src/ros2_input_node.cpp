// dogm_bridge --ros2-input: ROS 2 radar topics and odometry in, rdogm_msgs/RadarScan out on
// rt/radar/scan exactly as the replay mode publishes it. Listener threads parse and queue; the
// main thread assembles scans once odometry covers them, writes them (lossless, it blocks while
// dogm_node is behind) and logs one line of counters per period.
#include "rdogm/bridge/ros2_input_node.hpp"

#include <chrono>
#include <cstdio>
#include <memory>
#include <mutex>
#include <vector>

#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "radar_msgs/msg/RadarScanPubSubTypes.h"
#include "rdogm/bridge/ros2_input.hpp"
#include "rdogm/convert/convert.hpp"
#include "rdogm/convert/ros2_input.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/lossless_write.hpp"
#include "rdogm/dds/shutdown.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"

namespace rdogm::bridge {

namespace {

using Clock = std::chrono::steady_clock;

double nowS() { return std::chrono::duration<double>(Clock::now().time_since_epoch()).count(); }

int fail(const std::string& message) {
  std::fprintf(stderr, "dogm_bridge: %s\n", message.c_str());
  return 2;
}

}  // namespace

int runRos2Input(const Ros2InputOptions& options) {
  Ros2InputConfig config;
  try {
    config = Ros2InputConfig::fromYamlFile(options.sensors_file);
    if (!options.range_rate_override.empty()) {
      const RangeRateKind kind = options.range_rate_override == "compensated"
                                     ? RangeRateKind::kCompensated
                                     : RangeRateKind::kRaw;
      for (auto& [frame, s] : config.sensors) s.range_rate = kind;
      config.base_link.range_rate = kind;
    }
  } catch (const std::exception& e) {
    return fail(e.what());
  }
  const bool want_points = options.inputs != "returns";
  const bool want_returns = options.inputs != "points";

  dds::installShutdownHandlers();
  try {
    dds::ParticipantOptions popts;
    popts.domain_id = dds::resolveDomainId(options.domain);
    popts.name = "dogm_bridge";
    popts.profiles_file = options.profiles_file;
    popts.security_dir = options.security_dir;
    dds::Participant participant(popts);
    namespace topics = dds::topics;
    dds::Writer<rdogm_msgs::msg::RadarScanPubSubType> writer(participant, topics::kRadarScan,
                                                             topics::radarScanLosslessQos());
    const auto match_deadline =
        Clock::now() + std::chrono::duration_cast<Clock::duration>(
                           std::chrono::duration<double>(options.match_timeout_s));
    while (writer.matchedReaders() < options.wait_readers && Clock::now() < match_deadline &&
           !dds::waitForShutdown(std::chrono::milliseconds(20))) {
    }
    if (writer.matchedReaders() < options.wait_readers && !dds::shutdownRequested()) {
      std::fprintf(stderr, "dogm_bridge: no subscriber on %s within %g s; starting anyway\n",
                   topics::kRadarScan, options.match_timeout_s);
    }
    std::mutex mutex;
    Ros2Input input(config);

    auto onCloud = [&](const sensor_msgs::msg::PointCloud2& msg) {
      PendingScan p;
      RadarPointsInfo info;
      const std::string problem = convert::fromPointCloud2(msg, p.points, info);
      p.timestamp_us = convert::fromRosTime(msg.header().stamp());
      p.frame_id = msg.header().frame_id();
      p.received_s = nowS();
      std::lock_guard<std::mutex> lock(mutex);
      input.addRadar(std::move(p), true, problem, info.nonfinite);
    };
    auto onReturns = [&](const radar_msgs::msg::RadarScan& msg) {
      PendingScan p;
      RadarPointsInfo info;
      const std::string problem = convert::fromRadarReturns(msg, p.points, info);
      p.timestamp_us = convert::fromRosTime(msg.header().stamp());
      p.frame_id = msg.header().frame_id();
      p.received_s = nowS();
      std::lock_guard<std::mutex> lock(mutex);
      input.addRadar(std::move(p), false, problem, info.nonfinite);
    };
    std::string odometry_problem;
    std::uint64_t odometry_invalid = 0;
    auto onOdometry = [&](const nav_msgs::msg::Odometry& msg) {
      OdometrySample sample;
      const std::string problem = convert::fromOdometry(msg, sample);
      std::lock_guard<std::mutex> lock(mutex);
      if (problem.empty()) {
        input.addOdometry(sample);
      } else {
        ++odometry_invalid;
        odometry_problem = problem;
      }
    };

    std::unique_ptr<dds::Reader<sensor_msgs::msg::PointCloud2PubSubType>> points_reader;
    std::unique_ptr<dds::Reader<radar_msgs::msg::RadarScanPubSubType>> returns_reader;
    if (want_points) {
      points_reader = std::make_unique<dds::Reader<sensor_msgs::msg::PointCloud2PubSubType>>(
          participant, topics::kRos2Points, topics::ros2RadarQos(), onCloud);
    }
    if (want_returns) {
      returns_reader = std::make_unique<dds::Reader<radar_msgs::msg::RadarScanPubSubType>>(
          participant, topics::kRos2Returns, topics::ros2RadarQos(), onReturns);
    }
    dds::Reader<nav_msgs::msg::OdometryPubSubType> odom_reader(participant, topics::kRos2Odom,
                                                               topics::ros2OdomQos(), onOdometry);

    std::fprintf(stderr,
                 "dogm_bridge: ros2-input: %s%s%s + %s -> %s, %zu sensors from %s, domain %d\n",
                 want_points ? topics::kRos2Points : "", want_points && want_returns ? " + " : "",
                 want_returns ? topics::kRos2Returns : "", topics::kRos2Odom, topics::kRadarScan,
                 config.sensors.size(), options.sensors_file.c_str(), popts.domain_id);

    const auto start = Clock::now();
    const auto log_period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(options.log_period_s));
    auto next_log = start + log_period;
    std::vector<RadarScanData> ready;
    rdogm_msgs::msg::RadarScan msg;
    std::uint64_t write_failures = 0;
    dds::LosslessWriteState scan_writes(dds::LosslessPolicy{"dogm_bridge"});
    while (!dds::shutdownRequested()) {
      if (options.duration_s > 0.0 &&
          std::chrono::duration<double>(Clock::now() - start).count() >= options.duration_s) {
        break;
      }
      ready.clear();
      {
        std::lock_guard<std::mutex> lock(mutex);
        input.poll(nowS(), ready);
      }
      for (const RadarScanData& scan : ready) {
        convert::toMsg(scan, msg);
        // Lossless writer: blocks while dogm_node is behind; retried until it catches up
        // (rdogm/dds/lossless_write.hpp).
        if (scan_writes.write(writer, msg) == dds::WriteOutcome::kNoReaders) ++write_failures;
      }
      const auto now = Clock::now();
      if (now >= next_log) {
        Ros2InputCounters period;
        std::string problem, odom_problem;
        std::uint64_t odom_invalid = 0;
        {
          std::lock_guard<std::mutex> lock(mutex);
          period = input.takePeriod();
          problem = input.takeLastProblem();
          odom_problem = std::exchange(odometry_problem, std::string());
          odom_invalid = std::exchange(odometry_invalid, 0);
        }
        period.odometry_refused += odom_invalid;
        std::fprintf(stderr, "dogm_bridge: ros2-input: last %.1f s: %s, write_failures %llu\n",
                     options.log_period_s, period.summary().c_str(),
                     static_cast<unsigned long long>(write_failures));
        if (!problem.empty()) std::fprintf(stderr, "dogm_bridge: %s\n", problem.c_str());
        if (!odom_problem.empty()) std::fprintf(stderr, "dogm_bridge: %s\n", odom_problem.c_str());
        next_log = now + log_period;
      }
      dds::waitForShutdown(std::chrono::milliseconds(5));
    }
    writer.waitForAcknowledgments(std::chrono::seconds(5));
    Ros2InputCounters totals;
    {
      std::lock_guard<std::mutex> lock(mutex);
      input.takePeriod();
      totals = input.totals();
    }
    std::fprintf(stderr, "dogm_bridge: ros2-input done: %s\n", totals.summary().c_str());
    return 0;
  } catch (const std::exception& e) {
    return fail(e.what());
  }
}

}  // namespace rdogm::bridge
