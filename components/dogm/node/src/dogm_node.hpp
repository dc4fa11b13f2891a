// dogm_node: the DOGM component. RadarScan in (rt/radar/scan); the grid (rt/dogm/grid) at the
// configured output rate in scan time (config/dogm.yaml `output:`, default 20 Hz; 0 = after every
// update), the objects (rt/dogm/objects) and their rviz2 markers (rt/dogm/markers) with each
// published grid or after every scan, and the ROS 2 occupancy view (rt/dogm/occupancy) from
// published grids at its own rate. The filter runs every step for every scan whatever the output
// rate. The shape of a ROS 2 component: the constructor reads the parameters and makes the
// endpoints, onScan() is the one callback per scan; the filter, the object extraction and the
// reset rule are the library's rdogm::dogm::Pipeline (the same road as dogm_eval's), the cadence
// is rdogm::dogm::OutputSchedule, messages go through rdogm_convert.
//
// Two threads: the main thread takes a scan, updates the filter, publishes the grid (and the
// occupancy view) when due and hands what the object extraction needs (Pipeline::gather) to the
// extraction worker through a bounded queue; the worker extracts (Pipeline::finish) and publishes
// the objects and markers, in scan order. So the grid of a scan does not wait for the previous
// scan's extraction. Lossless: when the worker is behind, the main thread waits for a free slot
// (counted: "extraction waits" in the status line). At shutdown the last state goes out (grid,
// objects, occupancy view) when the schedule had not published it.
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
#include "rdogm/dogm/output_schedule.hpp"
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
  // Overrides of the config's output: section.
  std::optional<double> grid_rate_hz, occupancy_rate_hz;
  std::optional<std::string> objects;  ///< with_grid | every_scan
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
    bool timed = false;            ///< has a TimingLog row (not the state published at shutdown)
  };
  /// Counters of one log period (main thread).
  struct Stats {
    std::uint64_t scans = 0, grids = 0, invalid_msgs = 0, skipped = 0, resets = 0,
                  rejected_detections = 0, decimated_detections = 0, multipath_detections = 0,
                  extraction_waits = 0;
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
  /// The grid of the filter's current state (and the occupancy view when `view_now` or due);
  /// `timed`: its times go into the current scan's TimingLog row.
  void publishGrid(bool view_now, bool timed);
  /// The occupancy view of the last published grid (snapshot_).
  void publishView();
  /// Hands the current state to the extraction worker (objects and markers).
  void handOffObjects(bool timed);
  void extractAndPublish(Job& job);  ///< worker thread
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
  Clock::time_point next_log_;
  Clock::duration log_period_{};
  dogm::OutputSchedule grid_schedule_, occupancy_schedule_;
  std::int64_t state_stamp_us_ = 0;  ///< scan time of the filter's current state
  bool grid_behind_ = false;         ///< the current state has not been published as a grid
  bool objects_behind_ = false;      ///< ... nor handed to the extraction
  bool view_behind_ = false;         ///< a grid went out after the last occupancy view

  // extraction worker (objects_writes_ is read by the main thread after the worker stopped)
  std::mutex worker_stats_mutex_;
  WorkerStats worker_period_;
  dds::LosslessWriteState objects_writes_;
  rdogm_msgs::msg::DynamicObjectArray objects_msg_;
  visualization_msgs::msg::MarkerArray markers_msg_;
  std::unique_ptr<OrderedWorker<Job>> worker_;  ///< last: its thread uses everything above
};

}  // namespace rdogm::node
