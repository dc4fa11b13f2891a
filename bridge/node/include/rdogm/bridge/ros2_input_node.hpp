// dogm_bridge --ros2-input: the DDS wiring around rdogm::bridge::Ros2Input.
#pragma once

#include <optional>
#include <string>

namespace rdogm::bridge {

struct Ros2InputOptions {
  std::string sensors_file;         ///< config/sensors.yaml
  std::string inputs = "both";      ///< points | returns | both
  std::string range_rate_override;  ///< "", "raw" or "compensated"
  double duration_s = 0.0;          ///< 0: until SIGINT/SIGTERM
  double log_period_s = 1.0;
  /// Subscribers of rt/radar/scan to wait for (up to match_timeout_s) before subscribing to the
  /// ROS 2 topics; without them the first scans would be lost. Not fatal: it then starts anyway.
  int wait_readers = 1;
  double match_timeout_s = 30.0;
  std::optional<int> domain;
  std::string profiles_file;
  std::string security_dir;  ///< DDS Security identity folder (empty: off)
};

/// Runs until shutdown (or duration); returns the process exit code (0, or 2 with one line on
/// stderr for a bad config or DDS set-up error).
int runRos2Input(const Ros2InputOptions& options);

}  // namespace rdogm::bridge
