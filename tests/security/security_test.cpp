// DDS Security over loopback (docs/security.md). The test PKI is made at test time by
// config/security/make_test_pki.sh (and a second, foreign one); the components run as processes
// with --secure.
// 1. Secured bridge -> dogm_node -> exporter and a secured viewer: every scan becomes a grid the
//    viewer receives; the exporter receives every grid; pipeline.sh --secure scores every frame.
// 2. Outsiders (a plain participant without certificate; a certificate of another CA) never
//    match: they receive no grid while grids flow, and the node never sees their scans.
// 3. A valid identity without permission for a topic (occupancy_viewer) is refused there: Fast DDS
//    2.9 fails create_datareader / create_datawriter; on the topic it may read it gets data.
// 4. config/dds/secure.xml, the profiles-file way, is the same thing as --secure; a bad --secure
//    folder is exit 2 with one line.
// 5. The cost of security (discovery time, grid latency) is measured and printed, not asserted.
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <regex>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "../common/process.hpp"
#include "../dds/dds_test_util.hpp"
#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "octomap_msgs/msg/OctomapPubSubTypes.h"
#include "rdogm/convert/convert.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm_msgs/msg/DynamicGridPubSubTypes.h"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"

namespace fs = std::filesystem;
namespace topics = rdogm::dds::topics;
using Clock = std::chrono::steady_clock;
using GridType = rdogm_msgs::msg::DynamicGridPubSubType;
using ScanType = rdogm_msgs::msg::RadarScanPubSubType;

namespace {

/// Domain offsets from RDOGM_TEST_DOMAIN (70): one per test, docs/dds.md lists 70-79.
enum DomainOffset {
  kPipelineDomain = 0,
  kPlainDomain = 1,
  kPermissionDomain = 2,
  kPipelineScriptDomain = 3,
  kForeignDomain = 4,
  kProfileDomain = 5,
  kCostPlainDomain = 6,
  kCostSecureDomain = 7,
};

/// The number after the last `key` in `text` (e.g. "stopped: " -> scans), or -1.
long long numberAfter(const std::string& text, const std::string& key) {
  const auto pos = text.rfind(key);
  if (pos == std::string::npos) return -1;
  return std::atoll(text.c_str() + pos + key.size());
}

/// Writes on a bounded KEEP_ALL writer: write() gives up after its blocking time while the reader
/// is behind (dogm_node's first cycles are slow on a loaded machine); retry up to `timeout`.
template <class W, class M>
bool writeWithin(W& writer, const M& msg, std::chrono::seconds timeout) {
  const auto deadline = Clock::now() + timeout;
  while (!writer.write(msg)) {
    if (Clock::now() >= deadline) return false;
  }
  return true;
}

/// A scan of a wall 20 m ahead of the front radar at `t_us` (what the node test uses).
rdogm_msgs::msg::RadarScan wallScan(std::int64_t t_us) {
  rdogm::RadarScanData scan;
  scan.timestamp_us = t_us;
  scan.sensor.id = 1;
  scan.sensor.x_m = 3.9;
  scan.sensor.fov_half_rad = 0.8;
  scan.sensor.max_range_m = 80.0;
  for (int k = 0; k < 20; ++k) {
    rdogm::Detection d;
    d.x_m = 23.9;
    d.y_m = -5.0 + 0.5 * k;
    d.range_m = std::hypot(20.0, d.y_m);
    d.azimuth_rad = std::atan2(d.y_m, 20.0);
    d.rcs_dbsm = 10.0;
    scan.detections.push_back(d);
  }
  rdogm_msgs::msg::RadarScan msg;
  rdogm::convert::toMsg(scan, msg);
  return msg;
}

std::int64_t gridStampUs(const rdogm_msgs::msg::DynamicGrid& g) {
  return rdogm::convert::fromRosTime(g.header().stamp());
}

class Security : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    root_ = rdogm::test::makeTempDir("rdogm_security");
    const std::string script = std::string(RDOGM_SOURCE_DIR) + "/config/security/make_test_pki.sh";
    pki_ok_ = std::system(("bash " + script + " " + (root_ / "pki").string() + " >" +
                           (root_ / "pki.log").string() + " 2>&1")
                              .c_str()) == 0 &&
              std::system(("bash " + script + " " + (root_ / "foreign").string() + " >>" +
                           (root_ / "pki.log").string() + " 2>&1")
                              .c_str()) == 0;
  }
  static void TearDownTestSuite() { fs::remove_all(root_); }

  void SetUp() override {
    ASSERT_TRUE(pki_ok_) << rdogm::test::readFile(root_ / "pki.log");
    dir_ = rdogm::test::makeTempDir("rdogm_security_case");
  }
  void TearDown() override {
    for (pid_t pid : children_) {
      kill(pid, SIGKILL);
      rdogm::test::waitProcess(pid, std::chrono::seconds(5));
    }
    fs::remove_all(dir_);
  }

  static std::string identity(const std::string& name) { return (root_ / "pki" / name).string(); }

  static rdogm::dds::ParticipantOptions options(int domain, const std::string& name,
                                                const std::string& security_dir) {
    rdogm::dds::ParticipantOptions o;
    o.domain_id = domain;
    o.name = name;
    o.security_dir = security_dir;
    return o;
  }

  pid_t spawn(const std::vector<std::string>& args, const std::string& log) {
    const pid_t pid = rdogm::test::spawnProcess(args, dir_ / log);
    if (pid > 0) children_.push_back(pid);
    return pid;
  }
  /// SIGTERM and the exit code (-1 after 30 s).
  int stop(pid_t pid) {
    kill(pid, SIGTERM);
    children_.erase(std::remove(children_.begin(), children_.end(), pid), children_.end());
    return rdogm::test::waitProcess(pid, std::chrono::seconds(30));
  }
  int waitExit(pid_t pid, std::chrono::seconds timeout) {
    children_.erase(std::remove(children_.begin(), children_.end(), pid), children_.end());
    return rdogm::test::waitProcess(pid, timeout);
  }
  pid_t startNode(int domain, const std::vector<std::string>& dds_args) {
    std::vector<std::string> args = {std::string(RDOGM_BIN_DIR) + "/dogm_node",
                                     "--domain",
                                     std::to_string(domain),
                                     "--grid-rate",
                                     "0",
                                     "--objects",
                                     "every_scan",
                                     "--occupancy-rate",
                                     "0",
                                     "--log-period",
                                     "0.5"};
    args.insert(args.end(), dds_args.begin(), dds_args.end());
    return spawn(args, "node.log");
  }
  std::string log(const std::string& name) const { return rdogm::test::readFile(dir_ / name); }

  void simulate(const fs::path& ds, int duration_s) {
    ASSERT_EQ(std::system((std::string(RDOGM_BIN_DIR) +
                           "/dogm_sim --scenario crossing_vehicle --sensors paper --duration " +
                           std::to_string(duration_s) + " --out " + ds.string() + " 2>/dev/null")
                              .c_str()),
              0);
  }

  /// Outsiders next to a secured node (one reading grids, one writing scans): written `kScans`
  /// secured scans and `kScans` of the outsider's, the secured viewer gets exactly the secured
  /// grids, the outsiders match nothing and receive no grid, and the node processed only the
  /// secured scans.
  void expectOutsiderShutOut(int domain, const rdogm::dds::ParticipantOptions& reader_options,
                             const rdogm::dds::ParticipantOptions& writer_options) {
    constexpr int kScans = 20;
    rdogm::dds::Participant outsider_reader(reader_options);
    rdogm::dds::Reader<GridType> outsider_grids(outsider_reader, topics::kGrid,
                                                topics::gridReaderQos());
    rdogm::dds::Participant outsider_writer(writer_options);
    rdogm::dds::Writer<ScanType> outsider_scans(outsider_writer, topics::kRadarScan,
                                                topics::radarScanQos());

    // The secured viewer takes grids as they come (on the listener thread): a lossless reader
    // that is not read would hold the node's grid writer and so its scan reader.
    std::mutex mutex;
    std::set<std::int64_t> received;
    rdogm::dds::Participant viewer(options(domain, "viewer", identity("viewer")));
    rdogm::dds::Reader<GridType> grids(viewer, topics::kGrid, topics::gridReaderAllQos(),
                                       [&](const rdogm_msgs::msg::DynamicGrid& g) {
                                         std::lock_guard<std::mutex> lock(mutex);
                                         received.insert(gridStampUs(g));
                                       });
    rdogm::dds::Participant bridge(options(domain, "bridge", identity("bridge")));
    rdogm::dds::Writer<ScanType> scans(bridge, topics::kRadarScan, topics::radarScanLosslessQos());
    const pid_t node = startNode(domain, {"--secure", identity("dogm_node")});
    ASSERT_GT(node, 0);
    ASSERT_TRUE(grids.waitForMatch(1, std::chrono::seconds(30))) << log("node.log");
    ASSERT_TRUE(scans.waitForMatch(1, std::chrono::seconds(30))) << log("node.log");
    // The outsider was there before the node: had it been admitted, it would have matched by now
    // (the secured endpoints above did). A bounded wait on top.
    EXPECT_FALSE(outsider_scans.waitForMatch(1, std::chrono::seconds(3)));
    EXPECT_EQ(outsider_grids.matchedWriters(), 0);

    std::set<std::int64_t> secured_stamps;
    for (int k = 0; k < kScans; ++k) {
      const std::int64_t t_secured = 1000000 + 100000 * k;
      const std::int64_t t_injected = t_secured + 50000;  // between two secured scans
      ASSERT_TRUE(writeWithin(scans, wallScan(t_secured), std::chrono::seconds(20)));
      outsider_scans.write(wallScan(t_injected));
      secured_stamps.insert(t_secured);
    }
    ASSERT_TRUE(scans.waitForAcknowledgments(std::chrono::seconds(20)));

    rdogm::dds::detail::waitUntil([&] { return grids.received() >= secured_stamps.size(); },
                                  std::chrono::seconds(20));
    // Anything beyond the secured grids (an injected scan's grid) would arrive right behind them.
    std::this_thread::sleep_for(std::chrono::seconds(1));
    rdogm_msgs::msg::DynamicGrid g;
    std::size_t outsider_received = 0;
    while (outsider_grids.take(g)) ++outsider_received;

    EXPECT_EQ(grids.received(), secured_stamps.size());
    {
      std::lock_guard<std::mutex> lock(mutex);
      EXPECT_EQ(received, secured_stamps);
    }
    EXPECT_EQ(outsider_received, 0u);
    EXPECT_EQ(outsider_scans.matchedReaders(), 0);
    EXPECT_EQ(outsider_grids.matchedWriters(), 0);
    EXPECT_EQ(stop(node), 0) << log("node.log");
    // The node's own count: it never took an outsider's scan (dropped or not).
    EXPECT_EQ(numberAfter(log("node.log"), "stopped: "), kScans) << log("node.log");
  }

  static inline fs::path root_;
  static inline bool pki_ok_ = false;
  fs::path dir_;
  std::vector<pid_t> children_;
};

TEST_F(Security, SecuredBridgeNodeAndExporterDeliverEveryGridToASecuredViewer) {
  const std::string bin = RDOGM_BIN_DIR;
  const fs::path ds = dir_ / "ds";
  simulate(ds, 5);
  const int domain = rdogm::test::testDomain() + kPipelineDomain;
  rdogm::dds::Participant viewer(options(domain, "viewer", identity("viewer")));
  rdogm::dds::Reader<GridType> grids(viewer, topics::kGrid, topics::gridReaderAllQos());
  rdogm::dds::Reader<octomap_msgs::msg::OctomapPubSubType> octomaps(viewer, topics::kOctomap,
                                                                    topics::octomapQos());
  const pid_t node = startNode(domain, {"--secure", identity("dogm_node")});
  const pid_t exporter = spawn(
      {bin + "/static_map_exporter", "--out", (dir_ / "map.bt").string(), "--domain",
       std::to_string(domain), "--save-period", "1", "--secure", identity("static_map_exporter")},
      "exporter.log");
  ASSERT_GT(node, 0);
  ASSERT_GT(exporter, 0);
  // The node's grid has two secured readers: this viewer and the exporter.
  ASSERT_TRUE(grids.waitForMatch(1, std::chrono::seconds(30))) << log("node.log");
  ASSERT_TRUE(octomaps.waitForMatch(1, std::chrono::seconds(30))) << log("exporter.log");
  // ... and the exporter's reader has matched the node's grid writer (its status line says so;
  // under load secured discovery of that pair can take longer than the viewer's).
  const auto match_deadline = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (log("exporter.log").find("grid writers matched 1") == std::string::npos &&
         std::chrono::steady_clock::now() < match_deadline) {
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  ASSERT_NE(log("exporter.log").find("grid writers matched 1"), std::string::npos)
      << log("exporter.log");
  std::this_thread::sleep_for(std::chrono::seconds(1));  // the node's writer matches it too
  const pid_t bridge = spawn(
      {bin + "/dogm_bridge", "--dataset", ds.string(), "--sequence", "sequence_1", "--rate", "0",
       "--domain", std::to_string(domain), "--wait-readers", "1", "--secure", identity("bridge")},
      "bridge.log");
  ASSERT_GT(bridge, 0);

  std::size_t received = 0;
  std::int64_t last_t = 0;
  bool monotonic = true;
  rdogm_msgs::msg::DynamicGrid g;
  while (grids.takeWait(g, std::chrono::seconds(15))) {
    ++received;
    monotonic = monotonic && gridStampUs(g) > last_t;
    last_t = gridStampUs(g);
  }
  ASSERT_EQ(waitExit(bridge, std::chrono::seconds(30)), 0) << log("bridge.log");
  const long long published = numberAfter(log("bridge.log"), "done: ");
  ASSERT_GT(published, 50) << log("bridge.log");
  EXPECT_EQ(static_cast<long long>(received), published) << log("node.log");
  EXPECT_TRUE(monotonic);
  EXPECT_EQ(stop(node), 0) << log("node.log");
  EXPECT_EQ(numberAfter(log("node.log"), "stopped: "), published);
  EXPECT_EQ(stop(exporter), 0) << log("exporter.log");
  // Every grid reached the exporter over DDS; it integrated each one unless its queue dropped it
  // (latest-wins when it is slower than the node). Its shutdown line, written after its reader
  // is closed, has the final counts.
  const std::string exporter_log = log("exporter.log");
  const std::regex final_counts(
      R"(shutdown \(signal 15\): (\d+) grids integrated, (\d+) received, (\d+) dropped)");
  std::smatch counts;
  ASSERT_TRUE(std::regex_search(exporter_log, counts, final_counts)) << exporter_log;
  EXPECT_EQ(std::stoll(counts[2]), published) << exporter_log;
  EXPECT_EQ(std::stoll(counts[1]) + std::stoll(counts[3]), published) << exporter_log;
  EXPECT_GT(fs::file_size(dir_ / "map.bt"), 0u);
  octomap_msgs::msg::Octomap map;
  EXPECT_TRUE(octomaps.takeWait(map, std::chrono::seconds(5)));
  EXPECT_FALSE(map.data().empty());
}

TEST_F(Security, PipelineScriptWithSecureScoresEveryFrame) {
  const fs::path ds = dir_ / "ds", out = dir_ / "out";
  simulate(ds, 4);
  const int domain = rdogm::test::testDomain() + kPipelineScriptDomain;
  const std::string cmd =
      "RDOGM_NO_NETNS=1 RDOGM_BIN=" + std::string(RDOGM_BIN_DIR) + " bash " + RDOGM_SOURCE_DIR +
      "/scripts/pipeline.sh --dataset " + ds.string() + " --sequence sequence_1 --out " +
      out.string() + " --domain " + std::to_string(domain) + " --no-render --secure " +
      (root_ / "pki").string() + " >" + (dir_ / "pipeline.log").string() + " 2>&1";
  ASSERT_EQ(std::system(cmd.c_str()), 0) << log("pipeline.log");
  std::ifstream in(out / "metrics.json");
  const nlohmann::json metrics = nlohmann::json::parse(in);
  const long long published =
      numberAfter(rdogm::test::readFile(out / "logs/dogm_bridge.log"), "done: ");
  ASSERT_GT(published, 40);
  EXPECT_EQ(metrics.at("frames").get<long long>(), published);
  // Each component ran with its own identity.
  for (const char* name : {"dogm_node", "dogm_bridge", "dogm_recorder", "static_map_exporter"}) {
    EXPECT_TRUE(fs::exists(out / "logs" / (std::string(name) + ".log"))) << name;
  }
}

TEST_F(Security, ParticipantWithoutCertificateNeitherReadsGridsNorInjectsScans) {
  const int domain = rdogm::test::testDomain() + kPlainDomain;
  expectOutsiderShutOut(domain, options(domain, "plain_reader", ""),
                        options(domain, "plain_writer", ""));
}

TEST_F(Security, CertificateOfAnotherCaNeitherReadsGridsNorInjectsScans) {
  const int domain = rdogm::test::testDomain() + kForeignDomain;
  // Complete, self-consistent identities (their own CAs, governance and permissions for the
  // topics a viewer and a bridge use), just not from this domain's CAs.
  expectOutsiderShutOut(domain,
                        options(domain, "foreign_viewer", (root_ / "foreign" / "viewer").string()),
                        options(domain, "foreign_bridge", (root_ / "foreign" / "bridge").string()));
}

TEST_F(Security, IdentityWithoutTopicPermissionIsRefusedThereAndServedWhereAllowed) {
  const int domain = rdogm::test::testDomain() + kPermissionDomain;
  rdogm::dds::Participant restricted(
      options(domain, "occupancy_viewer", identity("occupancy_viewer")));
  // Fast DDS 2.9 checks the local permissions when the endpoint is created: create_datareader /
  // create_datawriter return null, which the DDS layer reports as DdsError.
  EXPECT_THROW(rdogm::dds::Reader<GridType>(restricted, topics::kGrid, topics::gridReaderQos()),
               rdogm::dds::DdsError);
  EXPECT_THROW(rdogm::dds::Writer<ScanType>(restricted, topics::kRadarScan, topics::radarScanQos()),
               rdogm::dds::DdsError);
  rdogm::dds::Reader<nav_msgs::msg::OccupancyGridPubSubType> occupancy(
      restricted, topics::kOccupancy, topics::occupancyQos());

  rdogm::dds::Participant bridge(options(domain, "bridge", identity("bridge")));
  rdogm::dds::Writer<ScanType> scans(bridge, topics::kRadarScan, topics::radarScanLosslessQos());
  // The bridge identity may not read grids either (its permissions list no rt/dogm/ topic).
  EXPECT_THROW(rdogm::dds::Reader<GridType>(bridge, topics::kGrid, topics::gridReaderQos()),
               rdogm::dds::DdsError);
  const pid_t node = startNode(domain, {"--secure", identity("dogm_node")});
  ASSERT_GT(node, 0);
  ASSERT_TRUE(scans.waitForMatch(1, std::chrono::seconds(30))) << log("node.log");
  ASSERT_TRUE(occupancy.waitForMatch(1, std::chrono::seconds(30))) << log("node.log");
  const std::int64_t kStamps[] = {1000000, 1100000, 1200000};
  for (std::int64_t t : kStamps)
    ASSERT_TRUE(writeWithin(scans, wallScan(t), std::chrono::seconds(20)));
  ASSERT_TRUE(scans.waitForAcknowledgments(std::chrono::seconds(10)));
  // --occupancy-rate 0: one view per grid; the reader keeps the last (keep last 1).
  nav_msgs::msg::OccupancyGrid occ;
  std::int64_t last = 0;
  const auto deadline = Clock::now() + std::chrono::seconds(20);
  while (last != kStamps[2] && Clock::now() < deadline) {
    if (occupancy.takeWait(occ, std::chrono::milliseconds(200)))
      last = rdogm::convert::fromRosTime(occ.header().stamp());
  }
  EXPECT_EQ(last, kStamps[2]);
  EXPECT_GT(occ.info().width(), 0u);
  EXPECT_EQ(stop(node), 0) << log("node.log");
  EXPECT_EQ(numberAfter(log("node.log"), "stopped: "), 3);
}

TEST_F(Security, SecureXmlProfileIsTheSameAsTheSecureOption) {
  const int domain = rdogm::test::testDomain() + kProfileDomain;
  // config/dds/secure.xml names /etc/rdogm/security/dogm_node: point it at the test PKI.
  std::string xml = rdogm::test::readFile(rdogm::test::profile("secure.xml"));
  const std::string from = "file:///etc/rdogm/security/";
  const std::string to = "file://" + (root_ / "pki").string() + "/";
  std::size_t replaced = 0;
  for (auto pos = xml.find(from); pos != std::string::npos; pos = xml.find(from, pos)) {
    xml.replace(pos, from.size(), to);
    ++replaced;
  }
  ASSERT_EQ(replaced, 6u);
  const fs::path profile = dir_ / "secure.xml";
  std::ofstream(profile) << xml;

  rdogm::dds::Participant plain(options(domain, "plain_outsider", ""));
  rdogm::dds::Reader<GridType> plain_grids(plain, topics::kGrid, topics::gridReaderQos());
  rdogm::dds::Participant viewer(options(domain, "viewer", identity("viewer")));
  rdogm::dds::Reader<GridType> grids(viewer, topics::kGrid, topics::gridReaderAllQos());
  rdogm::dds::Participant bridge(options(domain, "bridge", identity("bridge")));
  rdogm::dds::Writer<ScanType> scans(bridge, topics::kRadarScan, topics::radarScanLosslessQos());
  const pid_t node = startNode(domain, {"--profiles", profile.string()});
  ASSERT_GT(node, 0);
  ASSERT_TRUE(scans.waitForMatch(1, std::chrono::seconds(30))) << log("node.log");
  ASSERT_TRUE(grids.waitForMatch(1, std::chrono::seconds(30))) << log("node.log");
  for (int k = 0; k < 5; ++k)
    ASSERT_TRUE(writeWithin(scans, wallScan(1000000 + 100000 * k), std::chrono::seconds(20)));
  ASSERT_TRUE(scans.waitForAcknowledgments(std::chrono::seconds(10)));
  int received = 0;
  rdogm_msgs::msg::DynamicGrid g;
  while (received < 5 && grids.takeWait(g, std::chrono::seconds(10))) ++received;
  EXPECT_EQ(received, 5);
  EXPECT_EQ(plain_grids.matchedWriters(), 0);
  std::size_t plain_received = 0;
  while (plain_grids.take(g)) ++plain_received;
  EXPECT_EQ(plain_received, 0u);
  EXPECT_EQ(stop(node), 0) << log("node.log");
}

TEST_F(Security, BadSecurityFolderExitsWithCodeTwoNamingTheProblem) {
  const std::string bin = RDOGM_BIN_DIR;
  const std::string domain = std::to_string(rdogm::test::testDomain() + kPipelineDomain);
  // A folder that does not exist.
  EXPECT_EQ(waitExit(spawn({bin + "/dogm_node", "--domain", domain, "--secure", "/nonexistent/id"},
                           "missing.log"),
                     std::chrono::seconds(20)),
            2);
  EXPECT_NE(log("missing.log").find("dogm_node: security folder '/nonexistent/id' does not exist"),
            std::string::npos)
      << log("missing.log");
  // A folder without its permissions: refused before DDS starts.
  const fs::path partial = dir_ / "partial";
  fs::copy(identity("static_map_exporter"), partial);
  fs::remove(partial / "permissions.p7s");
  EXPECT_EQ(waitExit(spawn({bin + "/static_map_exporter", "--out", (dir_ / "map.bt").string(),
                            "--domain", domain, "--secure", partial.string()},
                           "partial.log"),
                     std::chrono::seconds(20)),
            2);
  EXPECT_NE(log("partial.log").find("cannot read permissions.p7s"), std::string::npos)
      << log("partial.log");
  EXPECT_FALSE(fs::exists(dir_ / "map.bt"));
  // Complete but inconsistent: another identity's private key. Fast DDS refuses the participant.
  const fs::path mixed = dir_ / "mixed";
  fs::copy(identity("dogm_node"), mixed);
  fs::copy_file(identity("bridge") + "/key.pem", mixed / "key.pem",
                fs::copy_options::overwrite_existing);
  EXPECT_EQ(waitExit(spawn({bin + "/dogm_node", "--domain", domain, "--secure", mixed.string()},
                           "mixed.log"),
                     std::chrono::seconds(20)),
            2);
  EXPECT_NE(log("mixed.log")
                .find("dogm_node: cannot create a DDS participant on domain " + domain +
                      " with the security files of"),
            std::string::npos)
      << log("mixed.log");
}

// ---- cost of security -----------------------------------------------------------------------

constexpr int kCostGrids = 100;  // 5 s at 20 Hz
constexpr int kCostCells = 500;

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch())
      .count();
}

/// Child process: a dogm_node-like writer of kCostGrids 500 x 500 grids at 20 Hz (send time in the
/// stamp), started when the reader is already up. `security_dir` "-" means plain. Writes "create_ms
/// match_ms" (its participant's creation; from its writer's creation to the match with the waiting
/// reader, i.e. discovery plus, when secure, the authentication handshake) into `result_file`.
/// Exit 0 when every grid was acknowledged.
int runCostWriter(const std::string& security_dir, int domain, const std::string& result_file) {
  const auto t0 = Clock::now();
  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "cost_writer";
  if (security_dir != "-") o.security_dir = security_dir;
  rdogm::dds::Participant participant(o);
  const auto t_created = Clock::now();
  rdogm::dds::Writer<GridType> writer(participant, topics::kGrid, topics::gridWriterQos());
  const auto t_writer = Clock::now();
  if (!writer.waitForMatch(1, std::chrono::seconds(30))) return 3;
  std::ofstream(result_file)
      << std::chrono::duration<double, std::milli>(t_created - t0).count() << " "
      << std::chrono::duration<double, std::milli>(Clock::now() - t_writer).count() << "\n";
  rdogm_msgs::msg::DynamicGrid g;
  const std::size_t n = static_cast<std::size_t>(kCostCells) * kCostCells;
  g.width(kCostCells);
  g.height(kCostCells);
  g.resolution(0.2f);
  for (auto* v : {&g.p_unknown(), &g.p_free(), &g.p_static(), &g.p_dynamic()}) v->assign(n, 7);
  for (std::uint32_t k = 0; k < 3000; ++k) {
    g.vel_cells().push_back(k * 83);
    for (auto* v : {&g.mean_vx(), &g.mean_vy(), &g.var_vx(), &g.var_vy(), &g.cov_vxy()})
      v->push_back(0.5f);
  }
  auto next = Clock::now();
  for (int k = 0; k < kCostGrids; ++k) {
    const std::int64_t t = nowNs();
    g.header().stamp().sec(static_cast<std::int32_t>(t / 1000000000));
    g.header().stamp().nanosec(static_cast<std::uint32_t>(t % 1000000000));
    g.sensor_id(static_cast<std::uint32_t>(k));
    if (!writer.write(g)) return 4;
    next += std::chrono::milliseconds(50);
    std::this_thread::sleep_until(next);
  }
  if (!writer.waitForAcknowledgments(std::chrono::seconds(10))) return 5;
  rdogm::dds::detail::waitUntil([&] { return writer.matchedReaders() == 0; },
                                std::chrono::seconds(10));
  return 0;
}

struct Cost {
  double create_ms = -1, discovery_ms = -1, median_ms = 0, p99_ms = 0;
  std::size_t received = 0;
  bool in_order = true;
  int writer_exit = -1;
};

Cost measureCost(const std::string& writer_dir, const std::string& reader_dir, int domain,
                 const fs::path& result_file) {
  Cost c;
  std::vector<double> latency_ms;
  int expected = 0;
  pid_t pid = -1;
  {
    rdogm::dds::ParticipantOptions o;
    o.domain_id = domain;
    o.name = "cost_reader";
    o.security_dir = reader_dir;
    rdogm::dds::Participant participant(o);
    rdogm::dds::Reader<GridType> reader(
        participant, topics::kGrid, topics::gridReaderAllQos(),
        [&](const rdogm_msgs::msg::DynamicGrid& g) {
          const std::int64_t sent =
              static_cast<std::int64_t>(g.header().stamp().sec()) * 1000000000 +
              g.header().stamp().nanosec();
          latency_ms.push_back(static_cast<double>(nowNs() - sent) * 1e-6);
          c.in_order = c.in_order && static_cast<int>(g.sensor_id()) == expected;
          ++expected;
        });
    const std::string domain_arg = std::to_string(domain);
    pid = fork();
    if (pid == 0) {
      execl("/proc/self/exe", "cost_writer", "--cost-writer", writer_dir.c_str(),
            domain_arg.c_str(), result_file.c_str(), static_cast<char*>(nullptr));
      _exit(127);
    }
    if (reader.waitForMatch(1, std::chrono::seconds(30))) {
      rdogm::dds::detail::waitUntil([&] { return reader.received() >= kCostGrids; },
                                    std::chrono::seconds(30));
    }
  }
  c.writer_exit = rdogm::test::waitProcess(pid, std::chrono::seconds(30));
  std::ifstream(result_file) >> c.create_ms >> c.discovery_ms;
  c.received = latency_ms.size();
  if (!latency_ms.empty()) {
    std::sort(latency_ms.begin(), latency_ms.end());
    c.median_ms = latency_ms[latency_ms.size() / 2];
    c.p99_ms = latency_ms[latency_ms.size() * 99 / 100];
  }
  return c;
}

TEST_F(Security, CostOfSecurityOnDiscoveryAndGridLatencyIsMeasured) {
  const Cost plain =
      measureCost("-", "", rdogm::test::testDomain() + kCostPlainDomain, dir_ / "plain.txt");
  const Cost secure =
      measureCost(identity("dogm_node"), identity("viewer"),
                  rdogm::test::testDomain() + kCostSecureDomain, dir_ / "secure.txt");
  for (const auto& [name, c] : {std::pair<const char*, const Cost&>{"plain", plain},
                                std::pair<const char*, const Cost&>{"secure", secure}}) {
    std::printf(
        "[ security ] %-6s participant created in %.1f ms, writer matched the waiting reader in "
        "%.1f ms; %zu/%d grids of 1.07 MB at 20 Hz, latency median %.2f ms, p99 %.2f ms\n",
        name, c.create_ms, c.discovery_ms, c.received, kCostGrids, c.median_ms, c.p99_ms);
  }
  // Delivery is asserted; times are printed for docs/security.md (a shared machine is noisy).
  EXPECT_EQ(plain.writer_exit, 0);
  EXPECT_EQ(secure.writer_exit, 0);
  EXPECT_EQ(plain.received, static_cast<std::size_t>(kCostGrids));
  EXPECT_EQ(secure.received, static_cast<std::size_t>(kCostGrids));
  EXPECT_TRUE(plain.in_order);
  EXPECT_TRUE(secure.in_order);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 5 && std::string(argv[1]) == "--cost-writer") {
    return runCostWriter(argv[2], std::atoi(argv[3]), argv[4]);
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
