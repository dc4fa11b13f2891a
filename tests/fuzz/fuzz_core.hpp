// The DOGM side of the message fuzz targets: what dogm_node does with one scan (update, objects,
// snapshot, the grid / occupancy / objects / marker messages), on a small grid so that a run
// takes well under a millisecond.
#pragma once

#include <memory>
#include <string>

#include "fuzz_util.hpp"
#include "rdogm/common/types.hpp"
#include "rdogm/convert/convert.hpp"
#include "rdogm/dogm/dogm_filter.hpp"
#include "rdogm/dogm/object_extractor.hpp"
#include "rdogm/dogm/object_params.hpp"
#include "rdogm/dogm/params.hpp"

namespace rdogm::fuzz {

/// config/dogm.yaml in mode `m`, shrunk to a 20 m grid at 0.5 m (40 x 40 cells) and 4000
/// particles.
inline dogm::DogmParams smallGridParams(dogm::Mode m) {
  dogm::DogmParams p = dogm::DogmParams::fromYamlFile(RDOGM_CONFIG_DIR "/dogm.yaml");
  p.applyMode(m);
  p.grid.size_m = 20.0;
  p.grid.resolution_m = 0.5;
  p.particles.max_particles = 4000;
  p.time.max_detections = 2000;
  p.validate();
  return p;
}

/// A filter and an object extractor as dogm_node holds them, plus the node's output messages.
class NodeCore {
 public:
  explicit NodeCore(dogm::Mode m)
      : filter_(smallGridParams(m), 1),
        extractor_(dogm::ObjectParams::fromYamlFile(RDOGM_CONFIG_DIR "/objects.yaml")) {}

  /// dogm_node's processScan after a successful fromMsg: update; unless skipped, objects,
  /// snapshot (checked: every cell valid) and the messages published from them.
  void process(const RadarScanData& scan) {
    const dogm::UpdateResult r = filter_.update(scan);
    if (r.status == dogm::UpdateStatus::kSkippedTimeBackwards ||
        r.status == dogm::UpdateStatus::kSkippedInvalid) {
      return;
    }
    if (r.status == dogm::UpdateStatus::kResetTimeJump) extractor_.reset();
    const auto& objects = extractor_.extract(filter_, scan.timestamp_us);
    filter_.snapshot(snapshot_);
    checkSnapshot(snapshot_);
    convert::toMsg(snapshot_, grid_msg_);
    convert::toOccupancyGrid(snapshot_, occupancy_msg_);
    convert::toMsg(objects, scan.timestamp_us, objects_msg_);
    convert::toMarkers(objects, scan.timestamp_us, markers_msg_);
  }

  /// Resets filter and extractor (each fuzz input starts from the same state).
  void reset() {
    filter_.reset();
    extractor_.reset();
  }

 private:
  dogm::DogmFilter filter_;
  dogm::ObjectExtractor extractor_;
  GridSnapshot snapshot_;
  rdogm_msgs::msg::DynamicGrid grid_msg_;
  nav_msgs::msg::OccupancyGrid occupancy_msg_;
  rdogm_msgs::msg::DynamicObjectArray objects_msg_;
  visualization_msgs::msg::MarkerArray markers_msg_;
};

}  // namespace rdogm::fuzz
