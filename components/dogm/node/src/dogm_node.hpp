// dogm_node: the DOGM component. RadarScan in (rt/radar/scan); after every update the grid
// (rt/dogm/grid), the objects (rt/dogm/objects) and their rviz2 markers (rt/dogm/markers), and at
// a configurable rate the ROS 2 occupancy view (rt/dogm/occupancy). The shape of a ROS 2
// component: the constructor reads the parameters and makes the endpoints, onScan() is the one
// callback per scan; the filter, the object extraction and the reset rule are the library's
// rdogm::dogm::Pipeline (the same road as dogm_eval's), messages go through rdogm_convert.
//
// Two threads: the main thread takes a scan, updates the filter, publishes the grid (and the
// occupancy view when due) and hands what the object extraction needs (Pipeline::gather) to the
// extraction worker through a bounded queue; the worker extracts (Pipeline::finish) and publishes
// the objects and markers, in scan order. So the grid of a scan does not wait for the previous
// scan's extraction. Lossless: when the worker is behind, the main thread waits for a free slot
// (counted: "extraction waits" in the status line).
#pragma once

#include <chrono>
#include <cstdint>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <vector>

#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "rdogm/common/ordered_worker.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/lossless_write.hpp"
#include "rdogm/dogm/pipeline.hpp"
#include "rdogm_msgs/msg/DynamicGridPubSubTypes.h"
#include "rdogm_msgs/msg/DynamicObjectArrayPubSubTypes.h"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"
#include "timing_log.hpp"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace rdogm::node {

/// The node's parameters (command line; the filter's and the extraction's are in the YAML files).
struct DogmNodeOptions {
  std::string config;          ///< DOGM parameters (config/dogm.yaml)
  std::string objects_config;  ///< object extraction parameters (config/objects.yaml)
  std::string mode;            ///< empty: the config's
  std::optional<int> threads;  ///< compute.threads override
  std::optional<int> domain;
  std::string profiles, secure_dir, timing_csv;
  double occupancy_rate_hz = 2.0;  ///< 0: after every update
  bool no_occupancy = false;
  double log_period_s = 1.0;
  std::uint64_t seed = 1;
};

class DogmNode {
 public:
  /// Throws std::exception with a one-line message when a parameter or an endpoint is refused.
  explicit DogmNode(const DogmNodeOptions& options);
  ~DogmNode();
  /// Takes and processes scans until a shutdown is requested, then processes the scans already
  /// received, publishes the last occupancy view and waits for the readers' acknowledgements.
  void spin();

 private:
  struct Job {
    dogm::ExtractionJob extraction;
    std::uint64_t timing_seq = 0;  ///< TimingLog row
  };
  /// Counters of one log period (main thread).
  struct Stats {
    std::uint64_t scans = 0, grids = 0, invalid_msgs = 0, skipped = 0, resets = 0,
                  rejected_detections = 0, decimated_detections = 0, extraction_waits = 0;
    std::vector<double> cycle_ms;    ///< filter update
    std::vector<double> publish_ms;  ///< snapshot, conversions and writes of grid, views, gather
  };
  /// Counters of one log period (extraction worker).
  struct WorkerStats {
    std::uint64_t frames = 0, objects = 0;
    std::vector<double> extract_ms;  ///< Pipeline::finish (HDBSCAN*, clusters, tracking)
    std::vector<double> publish_ms;  ///< conversions and writes of objects and markers
  };

  void onScan(Clock::time_point taken);
  void extractAndPublish(Job& job);  ///< worker thread
  void publishOccupancyIfDue(Clock::time_point now);
  void logStatus();

  DogmNodeOptions opt_;
  dogm::DogmParams params_;
  dogm::ObjectParams object_params_;
  TimingLog timing_;
  std::unique_ptr<dds::Participant> participant_;
  std::optional<dds::Reader<rdogm_msgs::msg::RadarScanPubSubType>> scan_reader_;
  std::optional<dds::Writer<rdogm_msgs::msg::DynamicGridPubSubType>> grid_writer_;
  std::optional<dds::Writer<nav_msgs::msg::OccupancyGridPubSubType>> occupancy_writer_;
  std::optional<dds::Writer<rdogm_msgs::msg::DynamicObjectArrayPubSubType>> objects_writer_;
  std::optional<dds::Writer<visualization_msgs::msg::MarkerArrayPubSubType>> markers_writer_;
  std::unique_ptr<dogm::Pipeline> pipeline_;

  // main thread
  rdogm_msgs::msg::RadarScan scan_msg_;
  RadarScanData scan_;
  GridSnapshot snapshot_;
  rdogm_msgs::msg::DynamicGrid grid_msg_;
  nav_msgs::msg::OccupancyGrid occupancy_msg_;
  Stats period_, total_;
  dds::LosslessWriteState grid_writes_;
  Clock::time_point next_log_, next_occupancy_;
  Clock::duration occupancy_period_{}, log_period_{};
  bool occupancy_pending_ = false;

  // extraction worker (objects_writes_ is read by the main thread after the worker stopped)
  std::mutex worker_stats_mutex_;
  WorkerStats worker_period_;
  dds::LosslessWriteState objects_writes_;
  rdogm_msgs::msg::DynamicObjectArray objects_msg_;
  visualization_msgs::msg::MarkerArray markers_msg_;
  std::unique_ptr<OrderedWorker<Job>> worker_;  ///< last: its thread uses everything above
};

}  // namespace rdogm::node
