// The project's topics and their QoS, in one place (docs/INTERFACES topics table; docs/dds.md).
#pragma once

#include "rdogm/dds/qos.hpp"

namespace rdogm::dds::topics {

inline constexpr const char* kRadarScan = "rt/radar/scan";
inline constexpr const char* kGrid = "rt/dogm/grid";
inline constexpr const char* kObjects = "rt/dogm/objects";
inline constexpr const char* kOccupancy = "rt/dogm/occupancy";
inline constexpr const char* kMarkers = "rt/dogm/markers";
inline constexpr const char* kOctomap = "rt/static_map/octomap";
inline constexpr const char* kRos2Points = "rt/radar/points";
inline constexpr const char* kRos2Returns = "rt/radar/returns";
inline constexpr const char* kRos2Odom = "rt/odom";

// History kind and depth are local policies (not part of QoS matching): any ROS 2 / DDS peer
// with the table's QoS matches the project's endpoints. The project's own endpoints on the
// pipeline path (bridge -> dogm_node -> recorder) use bounded KEEP_ALL so that a slow consumer
// slows the producer instead of losing scans or grids (docs/dds.md).

/// rt/radar/scan: reliable, volatile; the interface's "keep last 10" as a bound of 10 samples in
/// flight, lossless (the bridge blocks while dogm_node is behind).
inline TopicQos radarScanQos() { return TopicQos::reliableVolatile(10); }
inline TopicQos radarScanLosslessQos() { return TopicQos::lossless(10); }

/// rt/dogm/grid: reliable, volatile, keep last 1 for readers that want the latest grid (viewers,
/// the exporter). The writer keeps up to kGridWriterDepth grids (KEEP_ALL, bounded): with a depth
/// of 1 a multi-MB grid whose fragment needs a repair would be replaced by the next one before
/// the repair; readers that need every grid (the recorder) use gridReaderAllQos().
inline constexpr int kGridWriterDepth = 4;
inline TopicQos gridWriterQos() { return TopicQos::lossless(kGridWriterDepth); }
inline TopicQos gridReaderQos() { return TopicQos::reliableVolatile(1); }
inline TopicQos gridReaderAllQos() { return TopicQos::lossless(kGridWriterDepth); }

/// rt/dogm/objects: reliable, volatile, keep last 10 (lossless bound 10 for the recorder).
inline TopicQos objectsQos() { return TopicQos::reliableVolatile(10); }
inline TopicQos objectsLosslessQos() { return TopicQos::lossless(10); }
/// rt/dogm/occupancy and rt/static_map/octomap: reliable, transient local, keep last 1.
inline TopicQos occupancyQos() { return TopicQos::mapState(); }
inline TopicQos octomapQos() { return TopicQos::mapState(); }
/// rt/dogm/markers: reliable, volatile, keep last 1.
inline TopicQos markersQos() { return TopicQos::reliableVolatile(1); }
/// ROS 2 inputs.
inline TopicQos ros2RadarQos() { return TopicQos::ros2SensorData(); }
inline TopicQos ros2OdomQos() { return TopicQos::ros2Default(); }

}  // namespace rdogm::dds::topics
