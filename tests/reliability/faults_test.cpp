// Faults over loopback DDS, the components as separate processes:
// 1. dogm_node killed with SIGKILL mid-sequence and restarted (under another participant id)
//    while dogm_bridge keeps publishing: the exporter keeps running and keeps its map file, the
//    bridge finishes the sequence (its lossless writer stalls on the dead reader until the
//    participant lease runs out, then goes on with the new node), and the restarted node
//    publishes valid grids, one per scan it received.
// 2. Bridge faster than the node (--rate 0 against a 200 m grid): every scan is processed (bridge
//    published == node scans == node grids == scans of the sequence), resident memory bounded.
// 3. A malformed PointCloud2 sample into dogm_bridge --ros2-input (found by tests/fuzz): refused
//    and counted, the bridge goes on with the next cloud.
// Late joiners of rt/dogm/occupancy and rt/static_map/octomap are pinned elsewhere
// (docs/reliability.md).
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>

#include <octomap/OcTree.h>

#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "../common/process.hpp"
#include "../dds/dds_test_util.hpp"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "rdogm/convert/convert.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm_msgs/msg/DynamicGridPubSubTypes.h"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"

namespace fs = std::filesystem;
namespace topics = rdogm::dds::topics;
using namespace std::chrono_literals;

namespace {

std::string bin(const std::string& name) { return std::string(RDOGM_BIN_DIR) + "/" + name; }

/// Empty when every cell's probabilities are in [0, 1] and sum to 1 within the uint8 quantisation.
std::string gridProblem(const rdogm::GridSnapshot& g) {
  const std::size_t n = static_cast<std::size_t>(g.width) * static_cast<std::size_t>(g.height);
  if (n == 0 || g.p_unknown.size() != n) return "size";
  for (std::size_t i = 0; i < n; ++i) {
    const float s = g.p_unknown[i] + g.p_free[i] + g.p_static[i] + g.p_dynamic[i];
    if (std::fabs(s - 1.0f) > 2.0f / 255.0f)
      return "cell " + std::to_string(i) + " sums to " + std::to_string(s);
  }
  return "";
}

/// True while the child has not exited; does not reap it (waitProcess still gets its status).
/// Cells where unknown is not the likely state (p_unknown < 0.5).
long knownCells(const rdogm::GridSnapshot& g) {
  long n = 0;
  for (float u : g.p_unknown) n += u < 0.5f ? 1 : 0;
  return n;
}

bool running(pid_t pid) {
  siginfo_t info{};
  return waitid(P_PID, static_cast<id_t>(pid), &info, WEXITED | WNOHANG | WNOWAIT) == 0 &&
         info.si_pid == 0;
}

/// "dogm_node: stopped: S scans, G grids" → {S, G}; {-1, -1} when absent.
std::pair<long, long> nodeTotals(const std::string& log) {
  std::smatch m;
  static const std::regex re("stopped: ([0-9]+) scans, ([0-9]+) grids");
  if (!std::regex_search(log, m, re)) return {-1, -1};
  return {std::stol(m[1]), std::stol(m[2])};
}

/// "dogm_bridge: done: N scans published" → N; -1 when absent.
long bridgePublished(const std::string& log) {
  std::smatch m;
  static const std::regex re("done: ([0-9]+) scans published");
  return std::regex_search(log, m, re) ? std::stol(m[1]) : -1;
}

/// "dogm_bridge: sequence_1: N scans" → N.
long bridgeTotal(const std::string& log) {
  std::smatch m;
  static const std::regex re("sequence_1: ([0-9]+) scans, rate");
  return std::regex_search(log, m, re) ? std::stol(m[1]) : -1;
}

long rssKb(pid_t pid, const char* field) {
  std::ifstream in("/proc/" + std::to_string(pid) + "/status");
  std::string line;
  const std::string key = std::string(field) + ":";
  while (std::getline(in, line)) {
    if (line.rfind(key, 0) == 0) return std::stol(line.substr(key.size()));
  }
  return -1;
}

/// The PointCloud2 type support, except that is_bigendian leaves as the byte 2 (Fast CDR accepts
/// only 0 and 1): a malformed sample from some participant in the domain. The byte sits right
/// after the fields sequence, which for `fieldsEnd` fields ends `fieldsEnd` bytes into the payload.
class CorruptPointCloud2PubSubType : public sensor_msgs::msg::PointCloud2PubSubType {
 public:
  bool serialize(void* data, eprosima::fastrtps::rtps::SerializedPayload_t* payload) override {
    auto* cloud = static_cast<sensor_msgs::msg::PointCloud2*>(data);
    const bool big = cloud->is_bigendian();
    cloud->is_bigendian(false);
    if (!PointCloud2PubSubType::serialize(data, payload)) return false;
    std::vector<std::uint8_t> little(payload->data, payload->data + payload->length);
    cloud->is_bigendian(true);
    if (!PointCloud2PubSubType::serialize(data, payload)) return false;
    cloud->is_bigendian(big);
    for (std::uint32_t i = 0; i < payload->length; ++i) {
      if (payload->data[i] != little[i]) payload->data[i] = 2;  // the is_bigendian byte
    }
    return true;
  }
};

sensor_msgs::msg::PointCloud2 oneTargetCloud(std::int64_t t_us) {
  sensor_msgs::msg::PointCloud2 c;
  c.header().stamp(rdogm::convert::toRosTime(t_us));
  c.header().frame_id("radar_1");
  std::vector<sensor_msgs::msg::PointField> fields(4);
  const char* names[] = {"x", "y", "z", "radial_speed"};
  for (std::uint32_t k = 0; k < 4; ++k) {
    fields[k].name(names[k]);
    fields[k].offset(4 * k);
    fields[k].datatype(7);  // FLOAT32
    fields[k].count(1);
  }
  c.fields(fields);
  c.height(1);
  c.width(1);
  c.point_step(16);
  c.row_step(16);
  const float point[4] = {20.0f, 1.0f, 0.0f, -2.0f};
  std::vector<std::uint8_t> bytes(16);
  std::memcpy(bytes.data(), point, 16);
  c.data(bytes);
  return c;
}

class Faults : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = rdogm::test::makeTempDir("rdogm_faults");
    domain_ = std::to_string(rdogm::test::testDomain());
  }
  void TearDown() override {
    for (pid_t p : pids_) {
      if (p > 0 && running(p)) {
        kill(p, SIGKILL);
        rdogm::test::waitProcess(p, 5s);
      }
    }
    std::error_code ec;
    fs::remove_all(dir_, ec);
  }
  pid_t start(std::vector<std::string> args, const std::string& log) {
    args[0] = bin(args[0]);
    const pid_t p = rdogm::test::spawnProcess(args, dir_ / log);
    pids_.push_back(p);
    return p;
  }
  std::string log(const std::string& name) const { return rdogm::test::readFile(dir_ / name); }
  fs::path simulate(double duration_s) {
    const fs::path ds = dir_ / "dataset";
    const pid_t p = start({"dogm_sim", "--scenario", "crossing_vehicle", "--duration",
                           std::to_string(duration_s), "--out", ds.string()},
                          "sim.log");
    EXPECT_EQ(rdogm::test::waitProcess(p, 120s), 0) << log("sim.log");
    return ds;
  }
  std::vector<std::string> node(const std::vector<std::string>& extra = {}) const {
    // A grid and objects for every scan: what each scan's fate is, is what these tests count.
    std::vector<std::string> a{"dogm_node",   "--domain", domain_,     "--log-period", "0.5",
                               "--grid-rate", "0",        "--objects", "every_scan"};
    a.insert(a.end(), extra.begin(), extra.end());
    return a;
  }

  fs::path dir_;
  std::string domain_;
  std::vector<pid_t> pids_;
};

TEST_F(Faults, NodeKilledMidSequenceAndRestartedRecoversAndTheExporterKeepsItsMap) {
  const fs::path ds = simulate(10.0);
  const fs::path bt = dir_ / "map.bt";
  const pid_t exporter = start(
      {"static_map_exporter", "--out", bt.string(), "--save-period", "1", "--domain", domain_},
      "exporter.log");
  pid_t node1 = start(node(), "node1.log");

  rdogm::dds::ParticipantOptions o;
  o.domain_id = rdogm::test::testDomain();
  o.name = "faults_test";
  rdogm::dds::Participant participant(o);
  rdogm::dds::Reader<rdogm_msgs::msg::DynamicGridPubSubType> grids(participant, topics::kGrid,
                                                                   topics::gridReaderAllQos());
  ASSERT_TRUE(grids.waitForMatch(1, 20s)) << log("node1.log");
  const pid_t bridge =
      start({"dogm_bridge", "--dataset", ds.string(), "--sequence", "sequence_1", "--rate", "0.5",
             "--wait-readers", "1", "--match-timeout", "60", "--domain", domain_},
            "bridge.log");

  rdogm_msgs::msg::DynamicGrid msg;
  rdogm::GridSnapshot g;
  std::int64_t last_before = 0;
  long known_before = 0;
  int before = 0;
  while (before < 40 && grids.takeWait(msg, 20s)) {
    ASSERT_EQ(rdogm::convert::fromMsg(msg, g), "");
    ASSERT_EQ(gridProblem(g), "") << "grid " << before;
    last_before = g.timestamp_us;
    known_before = knownCells(g);
    ++before;
  }
  ASSERT_EQ(before, 40) << log("node1.log") << log("bridge.log");
  kill(node1, SIGKILL);
  EXPECT_EQ(rdogm::test::waitProcess(node1, 10s), 128 + SIGKILL);
  // What was in flight from the dead node may still arrive; then nothing until the restart.
  while (grids.takeWait(msg, 300ms)) {
  }
  EXPECT_TRUE(running(exporter)) << log("exporter.log");
  EXPECT_TRUE(running(bridge)) << log("bridge.log");
  // The exporter saves every second whether or not grids come: its file is there and loads.
  std::this_thread::sleep_for(1500ms);
  ASSERT_TRUE(fs::exists(bt)) << log("exporter.log");
  {
    octomap::OcTree t(0.1);
    EXPECT_TRUE(t.readBinary(bt.string()));
  }

  // The restarted node takes another participant id than the killed one (the shipped profile
  // plus <participantID>): with the same id it would listen on the same shared-memory ports, and
  // a Fast DDS 2.9 peer that had those ports open keeps writing into the killed node's segment
  // after the new node re-created it (seen as "fastrtps_port... (deleted)" in the peers' maps):
  // its scans or acknowledgements never reach the new node (docs/reliability.md). docs/dds.md
  // tells a supervisor that restarts a killed component to do the same.
  const fs::path node2_profile = dir_ / "node2_profile.xml";
  {
    std::string xml = rdogm::test::readFile(rdogm::test::profile("shm_large.xml"));
    const std::string rtps = "<rtps>";
    const auto at = xml.find(rtps);
    ASSERT_NE(at, std::string::npos);
    xml.insert(at + rtps.size(), "<participantID>9</participantID>");
    std::ofstream(node2_profile) << xml;
  }
  const pid_t node2 = start(node({"--profiles", node2_profile.string()}), "node2.log");
  int after = 0, first_valid_after = -1, recovered_at = -1;
  std::int64_t prev = 0, first_after = 0;
  bool increasing = true;
  // Every grid until the bridge has finished (it waits for the acknowledgement of its last scan)
  // and then 2 s without a new one.
  while (grids.takeWait(msg, running(bridge) ? 25s : 2s)) {
    ASSERT_EQ(rdogm::convert::fromMsg(msg, g), "");
    const std::string problem = gridProblem(g);
    EXPECT_EQ(problem, "") << "grid " << after << " after the restart";
    if (problem.empty() && first_valid_after < 0) first_valid_after = after;
    if (after == 0) first_after = g.timestamp_us;
    if (recovered_at < 0 && 10 * knownCells(g) >= 8 * known_before) recovered_at = after;
    if (after > 0 && g.timestamp_us <= prev) increasing = false;
    prev = g.timestamp_us;
    ++after;
  }
  const int bridge_rc = rdogm::test::waitProcess(bridge, 60s);
  const std::string blog = log("bridge.log");
  EXPECT_EQ(bridge_rc, 0) << blog;
  const long total = bridgeTotal(blog), published = bridgePublished(blog);
  EXPECT_EQ(published, total) << blog;

  kill(node2, SIGTERM);
  // 20 s: a grid blocked on a reader that stopped acknowledging is given up after 5 s
  EXPECT_EQ(rdogm::test::waitProcess(node2, 20s), 0) << log("node2.log");
  const auto [scans2, grids2] = nodeTotals(log("node2.log"));
  std::printf(
      "[ numbers  ] before kill %d grids (last %lld us); restarted node: %ld scans, %ld grids, "
      "%d received here, first at %lld us; bridge %ld of %ld published\n",
      before, static_cast<long long>(last_before), scans2, grids2, after,
      static_cast<long long>(first_after), published, total);
  EXPECT_EQ(first_valid_after, 0) << "the restarted node's first grid is already valid";
  // Recovered: the restarted node knows (p_unknown < 0.5) at least 80 % as many cells as the
  // killed one did at its last grid, within 40 scans (8 per radar).
  std::printf(
      "[ numbers  ] known cells: %ld at the kill; 80 %% of it reached at grid %d after the "
      "restart\n",
      known_before, recovered_at);
  EXPECT_GE(recovered_at, 0);
  EXPECT_LE(recovered_at, 40);
  EXPECT_TRUE(increasing);
  EXPECT_GT(first_after, last_before);
  EXPECT_GE(after, 40) << "the restarted node processes the rest of the sequence\n"
                       << log("node2.log") << log("exporter.log");
  EXPECT_EQ(scans2, grids2) << "one grid per scan received";
  // Lost: only what was in flight at the kill: the bridge's 10-deep history for the dead reader,
  // the dead node's 10-deep queue, the scan in its hands and the grids in its 4-deep writer
  // history that had not reached this reader; the bridge stalls on the dead reader until its
  // lease (10 s) runs out instead of publishing into the void.
  EXPECT_LE(published - before - grids2, 25)
      << "scans neither in a grid of node 1 we saw nor of node 2";
  EXPECT_GE(grids2, after);
  EXPECT_LE(grids2 - after, 5)
      << "nearly every grid of the new node reached a reader matched early";

  kill(exporter, SIGTERM);
  EXPECT_EQ(rdogm::test::waitProcess(exporter, 20s), 0) << log("exporter.log");
  const std::string elog = log("exporter.log");
  EXPECT_EQ(elog.find("save failed"), std::string::npos) << elog;
  EXPECT_EQ(elog.find("grid refused"), std::string::npos) << elog;
  octomap::OcTree final_map(0.1);
  EXPECT_TRUE(final_map.readBinary(bt.string()));
}

TEST_F(Faults, BridgeFasterThanASlowNodeLosesNothingAndMemoryStaysBounded) {
  const fs::path ds = simulate(4.0);
  const fs::path cfg = dir_ / "large_grid.yaml";
  std::ofstream(cfg) << "grid: {size_m: 200.0, resolution_m: 0.2}\n";
  const pid_t n = start(node({"--config", cfg.string()}), "node.log");
  const pid_t bridge =
      start({"dogm_bridge", "--dataset", ds.string(), "--sequence", "sequence_1", "--rate", "0",
             "--wait-readers", "1", "--match-timeout", "60", "--domain", domain_},
            "bridge.log");
  // Sample the node's resident memory while the bridge pushes as fast as flow control lets it:
  // from its first published scan on (before that the node may still be starting on a loaded
  // machine: an early sample of 100 MB against the 215 MB it holds once grids flow was seen).
  std::vector<long> rss;
  bool publishing = false;
  while (running(bridge)) {
    if (!publishing)
      publishing = log("bridge.log").find("dogm_bridge: scans ") != std::string::npos;
    const long kb = publishing ? rssKb(n, "VmRSS") : 0;
    if (kb > 0) rss.push_back(kb);
    std::this_thread::sleep_for(100ms);
  }
  const int bridge_rc = rdogm::test::waitProcess(bridge, 5s);
  const std::string blog = log("bridge.log");
  const long peak_kb = rssKb(n, "VmHWM");
  kill(n, SIGTERM);
  EXPECT_EQ(rdogm::test::waitProcess(n, 60s), 0) << log("node.log");
  ASSERT_EQ(bridge_rc, 0) << blog;
  const long total = bridgeTotal(blog), published = bridgePublished(blog);
  const auto [scans, grids] = nodeTotals(log("node.log"));
  ASSERT_GE(rss.size(), 4u) << "the run was too short to sample";
  const long early_kb = rss[rss.size() / 4];
  std::printf(
      "[ numbers  ] 200 m grid, --rate 0: %ld scans in the sequence, %ld published, node %ld "
      "scans / %ld grids; node RSS %ld kB at 1/4 of the run, peak %ld kB (%zu samples)\n",
      total, published, scans, grids, early_kb, peak_kb, rss.size());
  EXPECT_GT(total, 100);
  EXPECT_EQ(published, total);
  EXPECT_EQ(scans, total) << "every published scan reached the node";
  EXPECT_EQ(grids, total) << "and became a grid";
  EXPECT_NE(log("node.log").find("grid 1000 x 1000"), std::string::npos) << log("node.log");
  // Bounded: a queue of every waiting scan would grow with the run; the node's history is 10.
  // Not under AddressSanitizer (build-asan): freed memory stays in its quarantine (256 MB), so
  // resident memory says nothing about the program's (measured: +244 MB, flat without ASan).
#ifndef __SANITIZE_ADDRESS__
  EXPECT_LE(peak_kb - early_kb, 32 * 1024) << "node resident memory grew during the run";
#endif
}

// tests/fuzz fuzz_ros2_input, crash-c07955db: Fast CDR threw on such a sample inside the
// generated PointCloud2PubSubType::deserialize, which Fast DDS calls in DataReader::take without a
// try, on the bridge's listener thread: the exception ended dogm_bridge. Since
// idl/patch_type_support.cmake the type support refuses the bytes and Fast DDS 2.9 drops the
// sample (take skips a sample whose deserialize fails); the clouds before and after it become
// scans and the bridge exits normally.
TEST_F(Faults, MalformedPointCloud2IsRefusedAndTheRos2BridgeGoesOn) {
  rdogm::dds::ParticipantOptions o;
  o.domain_id = rdogm::test::testDomain();
  o.name = "faults_ros2_input_test";
  rdogm::dds::Participant participant(o);
  rdogm::dds::Reader<rdogm_msgs::msg::RadarScanPubSubType> scans(participant, topics::kRadarScan,
                                                                 topics::radarScanLosslessQos());
  rdogm::dds::Writer<sensor_msgs::msg::PointCloud2PubSubType> clouds(
      participant, topics::kRos2Points, topics::ros2RadarQos());
  rdogm::dds::Writer<nav_msgs::msg::OdometryPubSubType> odometry(participant, topics::kRos2Odom,
                                                                 topics::ros2OdomQos());
  o.name = "faults_ros2_input_injector";
  rdogm::dds::Participant injector(o);  // its own participant: another type support, same name
  rdogm::dds::Writer<CorruptPointCloud2PubSubType> corrupt(injector, topics::kRos2Points,
                                                           topics::ros2RadarQos());
  const pid_t bridge = start({"dogm_bridge", "--ros2-input", "--inputs", "points", "--domain",
                              domain_, "--progress-period", "0.5"},
                             "bridge.log");
  ASSERT_TRUE(clouds.waitForMatch(1, 20s)) << log("bridge.log");
  ASSERT_TRUE(corrupt.waitForMatch(1, 20s)) << log("bridge.log");
  ASSERT_TRUE(odometry.waitForMatch(1, 20s)) << log("bridge.log");
  ASSERT_TRUE(scans.waitForMatch(1, 20s)) << log("bridge.log");

  for (int k = 0; k <= 8; ++k) {  // 1.0 .. 1.4 s, 8 m/s straight ahead
    nav_msgs::msg::Odometry m;
    m.header().stamp(rdogm::convert::toRosTime(1000000 + 50000 * k));
    m.header().frame_id("odom");
    m.child_frame_id("base_link");
    m.pose().pose().position().x(0.4 * k);
    m.pose().pose().orientation().w(1.0);
    m.twist().twist().linear().x(8.0);
    ASSERT_TRUE(odometry.write(m));
  }
  auto good = oneTargetCloud(1100000);
  ASSERT_TRUE(clouds.write(good));
  std::this_thread::sleep_for(200ms);
  auto bad = oneTargetCloud(1200000);
  ASSERT_TRUE(corrupt.write(bad));
  std::this_thread::sleep_for(200ms);
  good = oneTargetCloud(1300000);
  ASSERT_TRUE(clouds.write(good));

  std::vector<std::int64_t> stamps;
  rdogm_msgs::msg::RadarScan msg;
  while (stamps.size() < 2 && scans.takeWait(msg, 15s)) {
    rdogm::RadarScanData s;
    ASSERT_EQ(rdogm::convert::fromMsg(msg, s), "");
    stamps.push_back(s.timestamp_us);
  }
  EXPECT_EQ(stamps, (std::vector<std::int64_t>{1100000, 1300000}));
  ASSERT_TRUE(running(bridge)) << log("bridge.log");
  kill(bridge, SIGTERM);
  EXPECT_EQ(rdogm::test::waitProcess(bridge, 20s), 0) << log("bridge.log");
  const std::string l = log("bridge.log");
  EXPECT_NE(l.find("ros2-input done: clouds 2, returns 0, odometry 9, published 2, refused 0,"),
            std::string::npos)
      << l;
}

}  // namespace
