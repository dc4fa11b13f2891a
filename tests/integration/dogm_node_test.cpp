// dogm_node as a process over loopback DDS.
// 1. Fed by dogm_bridge with a simulated crossing car: one grid per scan, valid probabilities, the
//    car's cells dynamic near its true position, the occupancy view given to a late joiner.
// 2. Bad input (non-finite ego state, NaN detections, a timestamp going back, a 10 s gap): the
//    node reports, skips, and goes on; every grid it publishes stays valid.
// 2b. The node's objects equal those of the in-process pipeline (dogm_eval's) for the same
//    scans, across a filter reset.
// 3. Malformed CDR samples on rt/radar/scan (found by tests/fuzz): dropped, the node goes on.
// 4. A lossless grid reader that stops taking (so stops acknowledging): the node's grid writes
//    block and are reported; SIGTERM still stops it, the blocked grids given up and counted.
#include <gtest/gtest.h>
#include <signal.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <mutex>
#include <regex>
#include <string>
#include <thread>

#include "../common/process.hpp"
#include "../dds/dds_test_util.hpp"
#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "rdogm/convert/convert.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm/dogm/pipeline.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/objects_gt.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm_msgs/msg/DynamicGridPubSubTypes.h"
#include "rdogm_msgs/msg/DynamicObjectArrayPubSubTypes.h"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"

namespace fs = std::filesystem;
namespace topics = rdogm::dds::topics;

namespace {

/// Probabilities of every cell in [0, 1] and summing to 1 within the uint8 quantisation.
bool gridValid(const rdogm::GridSnapshot& g, std::string& why) {
  const std::size_t n = static_cast<std::size_t>(g.width) * g.height;
  if (g.p_unknown.size() != n) {
    why = "size";
    return false;
  }
  for (std::size_t i = 0; i < n; ++i) {
    const float s = g.p_unknown[i] + g.p_free[i] + g.p_static[i] + g.p_dynamic[i];
    if (std::fabs(s - 1.0f) > 2.0f / 255.0f) {
      why = "cell " + std::to_string(i) + " sums to " + std::to_string(s);
      return false;
    }
  }
  return true;
}

/// Largest P(dyn) within `radius_m` of (x, y).
float maxDynamicNear(const rdogm::GridSnapshot& g, double x, double y, double radius_m) {
  float best = 0.0f;
  const int r = static_cast<int>(std::ceil(radius_m / g.resolution_m));
  const int c0 = static_cast<int>(std::floor((x - g.origin_x_m) / g.resolution_m));
  const int r0 = static_cast<int>(std::floor((y - g.origin_y_m) / g.resolution_m));
  for (int row = r0 - r; row <= r0 + r; ++row) {
    for (int col = c0 - r; col <= c0 + r; ++col) {
      if (row < 0 || col < 0 || row >= g.height || col >= g.width) continue;
      best = std::max(best, g.p_dynamic[static_cast<std::size_t>(row) * g.width + col]);
    }
  }
  return best;
}

/// The RadarScan type support, except that every sample leaves with its first CDR byte set to 1
/// (the encapsulation must start with 0): a malformed sample from some participant in the domain.
class CorruptRadarScanPubSubType : public rdogm_msgs::msg::RadarScanPubSubType {
 public:
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    if (!RadarScanPubSubType::serialize(data, payload)) return false;
    payload->data[0] = 0x01;
    return true;
  }
};

/// A front radar at x = 3.9 m with one static target 20 m ahead.
rdogm::RadarScanData oneTargetScan() {
  rdogm::RadarScanData scan;
  scan.sensor.id = 1;
  scan.sensor.x_m = 3.9;
  scan.sensor.fov_half_rad = 0.8;
  scan.sensor.max_range_m = 80.0;
  rdogm::Detection d;
  d.x_m = 23.9;
  d.range_m = 20.0;
  d.rcs_dbsm = 10.0;
  scan.detections.push_back(d);
  return scan;
}

class DogmNode : public ::testing::Test {
 protected:
  void SetUp() override { dir_ = rdogm::test::makeTempDir("rdogm_node"); }
  void TearDown() override {
    if (node_pid_ > 0) {
      kill(node_pid_, SIGKILL);
      rdogm::test::waitProcess(node_pid_, std::chrono::seconds(5));
    }
    fs::remove_all(dir_);
  }
  /// Without `output`: a grid, objects and an occupancy view for every scan (the tests of what
  /// happens to single scans); {} runs the shipped output rates.
  void startNode(int domain,
                 std::vector<std::string> output = {"--grid-rate", "0", "--objects", "every_scan",
                                                    "--occupancy-rate", "0"}) {
    std::vector<std::string> args{std::string(RDOGM_BIN_DIR) + "/dogm_node", "--domain",
                                  std::to_string(domain), "--log-period", "0.5"};
    args.insert(args.end(), output.begin(), output.end());
    node_pid_ = rdogm::test::spawnProcess(args, dir_ / "node.log");
    ASSERT_GT(node_pid_, 0);
  }
  int stopNode() {
    kill(node_pid_, SIGTERM);
    const int rc = rdogm::test::waitProcess(node_pid_, std::chrono::seconds(20));
    node_pid_ = -1;
    return rc;
  }
  /// Sends empty scans at t_us, t_us + 1 ms, ... until `answered(t_us)` (waiting a while for a
  /// sample of the node stamped t_us or later) sees the node's answer. Each side of a DDS match
  /// sees it on its own: a sample the node writes before its writer has matched the test's reader
  /// never reaches that reader (volatile). After the handshake every later sample does. Returns
  /// the number of scans sent (the node uses each).
  template <class Answered>
  int handshake(rdogm::dds::Writer<rdogm_msgs::msg::RadarScanPubSubType>& writer, std::int64_t t_us,
                Answered answered) {
    rdogm::RadarScanData s = oneTargetScan();
    s.detections.clear();
    rdogm_msgs::msg::RadarScan msg;
    for (int k = 0; k < 100; ++k) {
      s.timestamp_us = t_us + 1000 * k;
      rdogm::convert::toMsg(s, msg);
      for (int tries = 0; !writer.write(msg); ++tries) {
        if (tries > 20) {
          ADD_FAILURE() << "handshake scan not written";
          return k;
        }
      }
      if (answered(t_us)) return k + 1;
    }
    ADD_FAILURE() << "the node never answered the handshake";
    return 100;
  }
  /// handshake() on a grid reader: the first grid stamped t_us or later.
  int gridHandshake(rdogm::dds::Writer<rdogm_msgs::msg::RadarScanPubSubType>& writer,
                    rdogm::dds::Reader<rdogm_msgs::msg::DynamicGridPubSubType>& grids,
                    std::int64_t t_us) {
    rdogm_msgs::msg::DynamicGrid m;
    return handshake(writer, t_us, [&](std::int64_t t0) {
      while (grids.takeWait(m, std::chrono::milliseconds(500))) {
        if (rdogm::convert::fromRosTime(m.header().stamp()) >= t0) return true;
      }
      return false;
    });
  }
  fs::path dir_;
  pid_t node_pid_ = -1;
};

// The shipped output rates (config/dogm.yaml output:): the grid at 20 Hz of scan time while the
// filter takes all of the paper set's ~98 scans/s, the objects with each grid, the occupancy view
// at 2 Hz, and at shutdown the state of the last scan.
TEST_F(DogmNode, SimulatedCrossingCarGivesValidGridsAtTheOutputRateWithTheCarDynamic) {
  const std::string bin = RDOGM_BIN_DIR;
  const fs::path ds = dir_ / "ds";
  ASSERT_EQ(std::system((bin +
                         "/dogm_sim --scenario crossing_vehicle --sensors paper --duration 5 "
                         "--out " +
                         ds.string() + " 2>/dev/null")
                            .c_str()),
            0);
  const int domain = rdogm::test::testDomain();
  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "node_test";
  rdogm::dds::Participant participant(o);
  rdogm::dds::Reader<rdogm_msgs::msg::DynamicGridPubSubType> grids(participant, topics::kGrid,
                                                                   topics::gridReaderAllQos());
  // Objects and views are taken as they come (a lossless reader that is not read holds the node).
  std::mutex mutex;
  std::vector<std::int64_t> object_stamps, view_stamps;
  std::uint32_t view_width = 0;
  std::string view_frame;
  rdogm::dds::Reader<rdogm_msgs::msg::DynamicObjectArrayPubSubType> objects(
      participant, topics::kObjects, topics::objectsLosslessQos(),
      [&](const rdogm_msgs::msg::DynamicObjectArray& m) {
        std::lock_guard<std::mutex> lock(mutex);
        object_stamps.push_back(rdogm::convert::fromRosTime(m.header().stamp()));
      });
  rdogm::dds::Reader<nav_msgs::msg::OccupancyGridPubSubType> occupancy(
      participant, topics::kOccupancy, topics::occupancyQos(),
      [&](const nav_msgs::msg::OccupancyGrid& m) {
        std::lock_guard<std::mutex> lock(mutex);
        view_stamps.push_back(rdogm::convert::fromRosTime(m.header().stamp()));
        view_width = m.info().width();
        view_frame = m.header().frame_id();
      });
  startNode(domain, {});
  ASSERT_TRUE(grids.waitForMatch(1, std::chrono::seconds(20)));
  ASSERT_TRUE(objects.waitForMatch(1, std::chrono::seconds(20)));
  ASSERT_TRUE(occupancy.waitForMatch(1, std::chrono::seconds(20)));
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the node's writers match us too
  const pid_t bridge =
      rdogm::test::spawnProcess({bin + "/dogm_bridge", "--dataset", ds.string(), "--sequence",
                                 "sequence_1", "--rate", "0", "--domain", std::to_string(domain)},
                                dir_ / "bridge.log");

  // Ground truth of the car by timestamp; the scan stamps of the sequence.
  std::map<std::int64_t, rdogm::radarscenes::GtObject> car;
  for (const auto& g :
       rdogm::radarscenes::readObjectsGt((ds / "sequence_1/objects_gt.csv").string()))
    if (g.label_id == 0) car[g.timestamp_us] = g;
  ASSERT_FALSE(car.empty());
  std::int64_t first_us = 0, last_us = 0;
  {
    const auto dataset = rdogm::radarscenes::Dataset::open(ds.string());
    auto reader = rdogm::radarscenes::SequenceReader::open(dataset, "sequence_1");
    rdogm::radarscenes::ScanRecord rec;
    ASSERT_TRUE(reader.next(rec));
    first_us = last_us = rec.scan.timestamp_us;
    while (reader.next(rec)) last_us = rec.scan.timestamp_us;
  }

  std::vector<std::int64_t> stamps;
  std::size_t invalid = 0, car_frames = 0, car_dynamic = 0;
  rdogm_msgs::msg::DynamicGrid msg;
  rdogm::GridSnapshot g;
  std::string why;
  auto take = [&](std::chrono::milliseconds wait) {
    while (grids.takeWait(msg, wait)) {
      ASSERT_EQ(rdogm::convert::fromMsg(msg, g), "");
      if (!gridValid(g, why)) ++invalid;
      stamps.push_back(g.timestamp_us);
      const auto it = car.find(g.timestamp_us);
      // Score the second half, once the filter had time to see the car.
      if (it != car.end() && g.timestamp_us > first_us + (last_us - first_us) / 2 &&
          std::hypot(it->second.x_seq_m - g.ego.x_m, it->second.y_seq_m - g.ego.y_m) < 40.0) {
        ++car_frames;
        if (maxDynamicNear(g, it->second.x_seq_m, it->second.y_seq_m, 2.5) > 0.5f) ++car_dynamic;
      }
    }
  };
  take(std::chrono::milliseconds(15000));
  EXPECT_EQ(rdogm::test::waitProcess(bridge, std::chrono::seconds(30)), 0)
      << rdogm::test::readFile(dir_ / "bridge.log");
  EXPECT_EQ(stopNode(), 0) << rdogm::test::readFile(dir_ / "node.log");
  take(std::chrono::milliseconds(2000));  // the state of the last scan, published at shutdown
  const std::string log = rdogm::test::readFile(dir_ / "node.log");

  ASSERT_GE(stamps.size(), 2u) << log;
  EXPECT_EQ(invalid, 0u) << why;
  EXPECT_EQ(stamps.front(), first_us);
  EXPECT_EQ(stamps.back(), last_us) << "the last state goes out at shutdown";
  // 20 Hz over the ~5 s sequence: the first scan at or after each due time (scans ~10 ms apart).
  const double span_s = static_cast<double>(last_us - first_us) * 1e-6;
  EXPECT_GE(static_cast<double>(stamps.size()), 20.0 * span_s - 1.0);
  EXPECT_LE(static_cast<double>(stamps.size()), 20.0 * span_s + 2.0);
  for (std::size_t k = 1; k + 1 < stamps.size(); ++k) {
    EXPECT_GE(stamps[k] - stamps[k - 1], 50000 - 15000) << "grid " << k;
    EXPECT_LE(stamps[k] - stamps[k - 1], 50000 + 15000) << "grid " << k;
  }
  EXPECT_NE(log.find("stopped: "), std::string::npos) << log;
  EXPECT_NE(log.find(" scans, " + std::to_string(stamps.size()) + " grids"), std::string::npos)
      << log;

  std::lock_guard<std::mutex> lock(mutex);
  // The objects: those of each published grid, same stamps, in order.
  EXPECT_EQ(object_stamps, stamps);
  // The occupancy view: at most 2 Hz of scan time, the last one of the last grid.
  ASSERT_FALSE(view_stamps.empty());
  EXPECT_EQ(view_width, msg.width());
  EXPECT_EQ(view_frame, "odom");
  EXPECT_EQ(view_stamps.back(), last_us);
  EXPECT_LE(static_cast<double>(view_stamps.size()), 2.0 * span_s + 2.0);

  ASSERT_GT(car_frames, 15u);
  // The node's wiring is under test here; the filter's detection quality is measured by dogm_eval
  // (docs/evaluation.md); this bound only guards against the node losing the car altogether.
  EXPECT_GE(static_cast<double>(car_dynamic) / static_cast<double>(car_frames), 0.6)
      << car_dynamic << " of " << car_frames << " frames show the car dynamic";
  EXPECT_NE(log.find("scans/s, cycle median"), std::string::npos) << log;
}

// dogm_node and dogm_eval run the same rdogm::dogm::Pipeline: the node's objects over DDS are
// those of the in-process pipeline (what dogm_eval scores) for the same scans, also across a
// filter reset (a 5 s time jump), where the tracks start again with the filter.
TEST_F(DogmNode, ObjectsOverDdsAreThoseOfTheInProcessPipelineAcrossAReset) {
  const std::string bin = RDOGM_BIN_DIR;
  const fs::path ds = dir_ / "ds";
  ASSERT_EQ(std::system((bin +
                         "/dogm_sim --scenario crossing_vehicle --sensors radarscenes --duration 8 "
                         "--seed 3 --out " +
                         ds.string() + " 2>/dev/null")
                            .c_str()),
            0);
  // The scans as the node receives them (through the message), those from about 5 s on 5 s later.
  std::vector<rdogm::RadarScanData> scans;
  {
    const auto dataset = rdogm::radarscenes::Dataset::open(ds.string());
    auto reader = rdogm::radarscenes::SequenceReader::open(dataset, "sequence_1");
    rdogm::radarscenes::ScanRecord rec;
    rdogm_msgs::msg::RadarScan m;
    while (reader.next(rec)) {
      rdogm::convert::toMsg(rec.scan, m);
      scans.emplace_back();
      ASSERT_EQ(rdogm::convert::fromMsg(m, scans.back()), "");
    }
  }
  const std::size_t jump = scans.size() * 5 / 8;
  for (std::size_t k = jump; k < scans.size(); ++k) scans[k].timestamp_us += 5000000;

  // dogm_eval's road, in process, shipped configs and the node's default seed (1).
  rdogm::dogm::Pipeline pipeline(
      rdogm::dogm::DogmParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/dogm.yaml"),
      rdogm::dogm::ObjectParams::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/objects.yaml"), 1);
  std::vector<std::vector<rdogm::ObjectState>> expected;
  rdogm_msgs::msg::DynamicObjectArray omsg;
  for (const auto& scan : scans) {
    ASSERT_TRUE(pipeline.process(scan).extract);
    std::vector<rdogm::ObjectState> objects;
    std::int64_t stamp = 0;
    rdogm::convert::toMsg(pipeline.objects(), scan.timestamp_us, omsg);  // the wire's precision
    ASSERT_EQ(rdogm::convert::fromMsg(omsg, objects, stamp), "");
    expected.push_back(objects);
  }

  const int domain = rdogm::test::testDomain() + 1;
  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "node_pipeline_test";
  rdogm::dds::Participant participant(o);
  rdogm::dds::Reader<rdogm_msgs::msg::DynamicObjectArrayPubSubType> objects_reader(
      participant, topics::kObjects, topics::objectsLosslessQos());
  rdogm::dds::Writer<rdogm_msgs::msg::RadarScanPubSubType> scan_writer(
      participant, topics::kRadarScan, topics::radarScanLosslessQos());
  startNode(domain);
  ASSERT_TRUE(scan_writer.waitForMatch(1, std::chrono::seconds(20)));
  ASSERT_TRUE(objects_reader.waitForMatch(1, std::chrono::seconds(20)));
  // Handshake scans 10 s before the sequence: its first scan then resets the node's filter to
  // the state after construction (a jump above time.max_gap_s), as a fresh pipeline starts.
  const std::int64_t t_handshake = scans.front().timestamp_us - 10000000;
  handshake(scan_writer, t_handshake, [&](std::int64_t t0) {
    while (objects_reader.takeWait(omsg, std::chrono::milliseconds(500))) {
      if (rdogm::convert::fromRosTime(omsg.header().stamp()) >= t0) return true;
    }
    return false;
  });
  std::size_t received = 0, reported = 0, reported_after_jump = 0;
  rdogm_msgs::msg::RadarScan smsg;
  std::vector<rdogm::ObjectState> got;
  auto check = [&](const rdogm_msgs::msg::DynamicObjectArray& m) {
    std::int64_t stamp = 0;
    ASSERT_EQ(rdogm::convert::fromMsg(m, got, stamp), "");
    if (stamp < scans.front().timestamp_us) return;  // a late answer to the handshake
    ASSERT_LT(received, scans.size());
    EXPECT_EQ(stamp, scans[received].timestamp_us) << "objects " << received;
    const auto& want = expected[received];
    ASSERT_EQ(got.size(), want.size()) << "scan " << received;
    for (std::size_t i = 0; i < got.size(); ++i) {
      EXPECT_EQ(got[i].id, want[i].id) << "scan " << received;
      EXPECT_EQ(got[i].cls, want[i].cls) << "scan " << received;
      EXPECT_EQ(got[i].x_m, want[i].x_m) << "scan " << received;
      EXPECT_EQ(got[i].y_m, want[i].y_m) << "scan " << received;
      EXPECT_EQ(got[i].vx_mps, want[i].vx_mps) << "scan " << received;
      EXPECT_EQ(got[i].vy_mps, want[i].vy_mps) << "scan " << received;
      EXPECT_EQ(got[i].age_s, want[i].age_s) << "scan " << received;
    }
    reported += got.size();
    if (received >= jump) reported_after_jump += got.size();
    ++received;
  };
  for (const auto& scan : scans) {
    rdogm::convert::toMsg(scan, smsg);
    while (!scan_writer.write(smsg)) {
      ASSERT_GT(scan_writer.matchedReaders(), 0) << rdogm::test::readFile(dir_ / "node.log");
    }
    while (objects_reader.take(omsg)) check(omsg);
  }
  while (received < scans.size() && objects_reader.takeWait(omsg, std::chrono::seconds(15))) {
    check(omsg);
  }
  EXPECT_EQ(received, scans.size());
  EXPECT_EQ(stopNode(), 0);
  const std::string log = rdogm::test::readFile(dir_ / "node.log");
  EXPECT_NE(log.find("filter reset"), std::string::npos) << log;
  // The comparison means something only if the car was reported on both sides of the jump.
  EXPECT_GT(reported, 60u);
  EXPECT_GT(reported_after_jump, 20u);
}

TEST_F(DogmNode, BadScansAreReportedSkippedAndTheNodeGoesOn) {
  const int domain = rdogm::test::testDomain() + 1;
  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "node_bad_input_test";
  rdogm::dds::Participant participant(o);
  rdogm::dds::Reader<rdogm_msgs::msg::DynamicGridPubSubType> grids(participant, topics::kGrid,
                                                                   topics::gridReaderAllQos());
  rdogm::dds::Writer<rdogm_msgs::msg::RadarScanPubSubType> scans(participant, topics::kRadarScan,
                                                                 topics::radarScanLosslessQos());
  startNode(domain);
  ASSERT_TRUE(scans.waitForMatch(1, std::chrono::seconds(20)));
  ASSERT_TRUE(grids.waitForMatch(1, std::chrono::seconds(20)));
  gridHandshake(scans, grids, 100);  // grids stamped 100 us, 1100 us, ...: taken here

  rdogm::RadarScanData scan;
  scan.sensor.id = 1;
  scan.sensor.x_m = 3.9;
  scan.sensor.fov_half_rad = 0.8;
  scan.sensor.max_range_m = 80.0;
  for (int k = 0; k < 20; ++k) {  // a wall 20 m ahead
    rdogm::Detection d;
    d.x_m = 23.9;
    d.y_m = -5.0 + 0.5 * k;
    d.range_m = std::hypot(20.0, d.y_m);
    d.azimuth_rad = std::atan2(d.y_m, 20.0);
    d.rcs_dbsm = 10.0;
    scan.detections.push_back(d);
  }
  rdogm_msgs::msg::RadarScan msg;
  auto send = [&](std::int64_t t_us, auto&& mutate) {
    rdogm::RadarScanData s = scan;
    s.timestamp_us = t_us;
    mutate(s);
    rdogm::convert::toMsg(s, msg);
    ASSERT_TRUE(scans.write(msg));
  };
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  send(1000000, [](rdogm::RadarScanData&) {});                       // good: grid 1
  send(1050000, [&](rdogm::RadarScanData& s) { s.ego.x_m = nan; });  // refused
  send(1100000, [&](rdogm::RadarScanData& s) {
    s.detections[3].rcs_dbsm = inf;  // grid 2
    s.detections[4].range_rate_compensated_mps = nan;
  });
  send(900000, [](rdogm::RadarScanData&) {});                             // backwards: skipped
  send(1150000, [&](rdogm::RadarScanData& s) { s.detections.clear(); });  // empty: grid 3
  send(11150000, [](rdogm::RadarScanData&) {});                           // 10 s gap: reset, grid 4
  send(11200000, [](rdogm::RadarScanData&) {});                           // grid 5
  ASSERT_TRUE(scans.waitForAcknowledgments(std::chrono::seconds(10)));

  std::vector<std::int64_t> stamps;
  rdogm_msgs::msg::DynamicGrid gmsg;
  rdogm::GridSnapshot g;
  std::string why;
  while (stamps.size() < 5 && grids.takeWait(gmsg, std::chrono::seconds(10))) {
    ASSERT_EQ(rdogm::convert::fromMsg(gmsg, g), "");
    EXPECT_TRUE(gridValid(g, why)) << why;
    if (g.timestamp_us >= 1000000) stamps.push_back(g.timestamp_us);  // not the handshake's
  }
  EXPECT_EQ(stamps, (std::vector<std::int64_t>{1000000, 1100000, 1150000, 11150000, 11200000}));
  EXPECT_FALSE(grids.takeWait(gmsg, std::chrono::milliseconds(500)));
  EXPECT_EQ(stopNode(), 0);
  const std::string log = rdogm::test::readFile(dir_ / "node.log");
  EXPECT_NE(log.find("non-finite ego state"), std::string::npos) << log;
  EXPECT_NE(log.find("scan skipped"), std::string::npos) << log;
  EXPECT_NE(log.find("non-finite detections 2"), std::string::npos) << log;
}

// tests/fuzz fuzz_radar_scan, crash-4e363dc5: Fast CDR threw on such a sample inside the
// generated RadarScanPubSubType::deserialize, which Fast DDS calls in DataReader::take_next_sample
// without a try: the exception ended dogm_node ("terminate called after throwing an instance of
// BadParamException"). Since idl/patch_type_support.cmake the type support refuses the bytes and
// Fast DDS 2.9 drops the sample; the node goes on with the next scan and exits normally.
TEST_F(DogmNode, MalformedCdrSamplesAreDroppedAndTheNodeGoesOn) {
  const int domain = rdogm::test::testDomain() + 1;
  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "node_malformed_sample_test";
  rdogm::dds::Participant participant(o);
  rdogm::dds::Reader<rdogm_msgs::msg::DynamicGridPubSubType> grids(participant, topics::kGrid,
                                                                   topics::gridReaderAllQos());
  rdogm::dds::Writer<rdogm_msgs::msg::RadarScanPubSubType> scans(participant, topics::kRadarScan,
                                                                 topics::radarScanLosslessQos());
  o.name = "node_malformed_sample_injector";
  rdogm::dds::Participant injector(o);  // its own participant: another type support, same name
  rdogm::dds::Writer<CorruptRadarScanPubSubType> corrupt(injector, topics::kRadarScan,
                                                         topics::radarScanLosslessQos());
  startNode(domain);
  ASSERT_TRUE(scans.waitForMatch(1, std::chrono::seconds(20)));
  ASSERT_TRUE(corrupt.waitForMatch(1, std::chrono::seconds(20)));
  ASSERT_TRUE(grids.waitForMatch(1, std::chrono::seconds(20)));
  const int handshakes = gridHandshake(scans, grids, 100);

  rdogm::RadarScanData scan = oneTargetScan();
  rdogm_msgs::msg::RadarScan msg;
  scan.timestamp_us = 1000000;
  rdogm::convert::toMsg(scan, msg);
  ASSERT_TRUE(scans.write(msg));  // grid 1
  ASSERT_TRUE(scans.waitForAcknowledgments(std::chrono::seconds(10)));
  for (int k = 0; k < 3; ++k) {
    scan.timestamp_us = 1050000 + 50000 * k;
    rdogm::convert::toMsg(scan, msg);
    ASSERT_TRUE(corrupt.write(msg));  // dropped
  }
  ASSERT_TRUE(corrupt.waitForAcknowledgments(std::chrono::seconds(10)));
  scan.timestamp_us = 1200000;
  rdogm::convert::toMsg(scan, msg);
  ASSERT_TRUE(scans.write(msg));  // grid 2: the node is still there
  ASSERT_TRUE(scans.waitForAcknowledgments(std::chrono::seconds(10)));

  std::vector<std::int64_t> stamps;
  rdogm_msgs::msg::DynamicGrid gmsg;
  rdogm::GridSnapshot g;
  while (stamps.size() < 2 && grids.takeWait(gmsg, std::chrono::seconds(10))) {
    ASSERT_EQ(rdogm::convert::fromMsg(gmsg, g), "");
    if (g.timestamp_us >= 1000000) stamps.push_back(g.timestamp_us);  // not the handshake's
  }
  EXPECT_EQ(stamps, (std::vector<std::int64_t>{1000000, 1200000}));
  EXPECT_EQ(stopNode(), 0);
  const std::string log = rdogm::test::readFile(dir_ / "node.log");
  const std::string used = std::to_string(2 + handshakes);
  EXPECT_NE(log.find("stopped: " + used + " scans, " + used + " grids"), std::string::npos) << log;
}

TEST_F(DogmNode, AReaderThatStopsAcknowledgingCannotKeepTheNodeFromStopping) {
  const int domain = rdogm::test::testDomain() + 1;
  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "node_stalled_reader_test";
  rdogm::dds::Participant participant(o);
  // Lossless (KEEP_ALL, 4 samples) and never taken: after 4 grids it acknowledges no more, the
  // node's writer (KEEP_ALL, 4) fills and its next write blocks.
  rdogm::dds::Reader<rdogm_msgs::msg::DynamicGridPubSubType> stalled(participant, topics::kGrid,
                                                                     topics::gridReaderAllQos());
  rdogm::dds::Writer<rdogm_msgs::msg::RadarScanPubSubType> scans(participant, topics::kRadarScan,
                                                                 topics::radarScanLosslessQos());
  startNode(domain);
  ASSERT_TRUE(scans.waitForMatch(1, std::chrono::seconds(20)));
  ASSERT_TRUE(stalled.waitForMatch(1, std::chrono::seconds(20)));

  rdogm::RadarScanData scan = oneTargetScan();
  rdogm_msgs::msg::RadarScan msg;
  constexpr int kScans = 12;  // within the node's 10-deep scan queue once it blocks
  for (int k = 0; k < kScans; ++k) {
    scan.timestamp_us = 1000000 + 50000 * k;
    rdogm::convert::toMsg(scan, msg);
    // lossless: a full writer history waits for the node's acknowledgements
    for (int tries = 0; !scans.write(msg); ++tries) ASSERT_LT(tries, 20) << "scan " << k;
  }
  ASSERT_TRUE(scans.waitForAcknowledgments(std::chrono::seconds(20)));
  // The stall is reported after 5 s.
  std::string log;
  for (int i = 0; i < 200 && log.find("write on rt/dogm/grid blocked") == std::string::npos; ++i) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
    log = rdogm::test::readFile(dir_ / "node.log");
  }
  ASSERT_NE(log.find("write on rt/dogm/grid blocked"), std::string::npos) << log;

  // Stopping: 5 s of grace for the blocked grid, the queued scans, 5 s for the acknowledgements.
  const auto t0 = std::chrono::steady_clock::now();
  kill(node_pid_, SIGTERM);
  const int rc = rdogm::test::waitProcess(node_pid_, std::chrono::seconds(40));
  const double stop_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  node_pid_ = -1;
  log = rdogm::test::readFile(dir_ / "node.log");
  EXPECT_EQ(rc, 0) << log;
  std::smatch m;
  static const std::regex re(
      "stopped: ([0-9]+) scans, ([0-9]+) grids, extraction waits [0-9]+, given up at shutdown "
      "([0-9]+) grids, 0 objects");
  ASSERT_TRUE(std::regex_search(log, m, re)) << log;
  const long scans_used = std::stol(m[1]), grids = std::stol(m[2]), given_up = std::stol(m[3]);
  std::printf("[ numbers  ] %ld scans, %ld grids delivered, %ld given up, stopped in %.1f s\n",
              scans_used, grids, given_up, stop_s);
  EXPECT_EQ(scans_used, kScans) << "the queued scans are still processed";
  EXPECT_EQ(grids + given_up, scans_used) << "every grid delivered or counted as given up";
  EXPECT_GE(given_up, 1);
  // Delivered: the 4 the reader holds and the 4 in the writer's history, which nobody
  // acknowledged either (counted as written: they are the middleware's now).
  EXPECT_GE(grids, 4);
  EXPECT_NE(log.find("given up, 1 matched readers did not acknowledge"), std::string::npos) << log;
  for (int i = 0; i < 50 && stalled.matchedWriters() > 0; ++i)
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  EXPECT_EQ(stalled.matchedWriters(), 0) << "the node left the domain";
}

}  // namespace
