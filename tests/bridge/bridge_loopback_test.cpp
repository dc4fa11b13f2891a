// dogm_bridge over loopback DDS: every scan of a simulated sequence reaches a reader, in order,
// none lost, content equal to what the RadarScenes-layout reader delivers; then exit code 0. The
// same for a synthetic nuScenes scene (tests/common/nuscenes_root.hpp) against the nuScenes reader.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../common/nuscenes_root.hpp"
#include "../common/process.hpp"
#include "../dds/dds_test_util.hpp"
#include "rdogm/convert/convert.hpp"
#include "rdogm/dataset/nuscenes.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"

namespace fs = std::filesystem;

namespace {

/// Starts dogm_bridge with `bridge_args` (after the executable; `--rate 0 --domain D` are added)
/// against a lossless scan reader on `domain`, takes up to `count` scans (20 s without one ends it)
/// and waits for the bridge to exit. Returns the scans; `exit_code` is the bridge's.
std::vector<rdogm::RadarScanData> replayAndReceive(const std::vector<std::string>& bridge_args,
                                                   int domain, const std::string& reader_name,
                                                   std::size_t count, const fs::path& log,
                                                   int& exit_code) {
  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = reader_name;
  rdogm::dds::Participant participant(o);
  rdogm::dds::Reader<rdogm_msgs::msg::RadarScanPubSubType> scans(
      participant, rdogm::dds::topics::kRadarScan, rdogm::dds::topics::radarScanLosslessQos());
  std::vector<std::string> cmd{std::string(RDOGM_BIN_DIR) + "/dogm_bridge"};
  cmd.insert(cmd.end(), bridge_args.begin(), bridge_args.end());
  for (const std::string& a :
       {std::string("--rate"), std::string("0"), std::string("--domain"), std::to_string(domain)}) {
    cmd.push_back(a);
  }
  std::vector<rdogm::RadarScanData> got;
  const pid_t pid = rdogm::test::spawnProcess(cmd, log);
  EXPECT_GT(pid, 0);
  if (pid <= 0) {
    exit_code = -1;
    return got;
  }
  rdogm_msgs::msg::RadarScan msg;
  while (got.size() < count && scans.takeWait(msg, std::chrono::seconds(20))) {
    rdogm::RadarScanData s;
    EXPECT_EQ(rdogm::convert::fromMsg(msg, s), "");
    got.push_back(s);
  }
  exit_code = rdogm::test::waitProcess(pid, std::chrono::seconds(60));
  return got;
}

TEST(BridgeLoopback, EveryScanOfASimulatedSequenceArrivesInOrderAndIntact) {
  const fs::path dir = rdogm::test::makeTempDir("rdogm_bridge");
  const std::string bin = RDOGM_BIN_DIR;
  ASSERT_EQ(std::system((bin +
                         "/dogm_sim --scenario crossing_vehicle --sensors paper --duration 4 "
                         "--out " +
                         (dir / "ds").string() + " 2>/dev/null")
                            .c_str()),
            0);
  // What the reader delivers in-process: the reference.
  const auto dataset = rdogm::radarscenes::Dataset::open((dir / "ds").string());
  auto reader = rdogm::radarscenes::SequenceReader::open(dataset, "sequence_1");
  std::vector<rdogm::RadarScanData> expected;
  rdogm::radarscenes::ScanRecord rec;
  while (reader.next(rec)) expected.push_back(rec.scan);
  ASSERT_GT(expected.size(), 100u);

  int exit_code = 0;
  const std::vector<rdogm::RadarScanData> got = replayAndReceive(
      {"--dataset", (dir / "ds").string(), "--sequence", "sequence_1"}, rdogm::test::testDomain(),
      "bridge_test_reader", expected.size(), dir / "bridge.log", exit_code);
  EXPECT_EQ(exit_code, 0) << "dogm_bridge failed: " << rdogm::test::readFile(dir / "bridge.log");

  ASSERT_EQ(got.size(), expected.size()) << "scans lost";
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].timestamp_us, expected[i].timestamp_us) << "order broken at " << i;
    ASSERT_EQ(got[i].sensor.id, expected[i].sensor.id);
    ASSERT_EQ(got[i].detections.size(), expected[i].detections.size());
    EXPECT_DOUBLE_EQ(got[i].ego.x_m, expected[i].ego.x_m);
    EXPECT_DOUBLE_EQ(got[i].ego.yaw_rad, expected[i].ego.yaw_rad);
    for (std::size_t k = 0; k < got[i].detections.size(); ++k) {
      EXPECT_NEAR(got[i].detections[k].range_rate_compensated_mps,
                  expected[i].detections[k].range_rate_compensated_mps, 1e-6);
      EXPECT_NEAR(got[i].detections[k].x_m, expected[i].detections[k].x_m, 1e-4);
    }
  }
  fs::remove_all(dir);
}

TEST(BridgeLoopback, EveryScanOfANuScenesSceneArrivesInOrder) {
  const fs::path dir = rdogm::test::makeTempDir("rdogm_bridge");
  const rdogm::test::MiniNuScenes mini(true);  // key frames and sweeps of two radars
  mini.write(dir / "nuscenes");
  // What the nuScenes reader delivers in-process with the bridge's default options: the reference.
  rdogm::dataset::NuScenesScene scene = rdogm::dataset::NuScenesScene::open(
      (dir / "nuscenes").string(), rdogm::test::kSceneName,
      rdogm::dataset::NuScenesOptions::fromYaml(std::string(RDOGM_CONFIG_DIR) +
                                                "/nuscenes_reader.yaml"));
  std::vector<rdogm::RadarScanData> expected;
  rdogm::radarscenes::ScanRecord rec;
  while (scene.next(rec)) expected.push_back(rec.scan);
  ASSERT_EQ(expected.size(), mini.scans().size());

  // A domain of its own: nothing left of the previous bridge run can reach this reader.
  int exit_code = 0;
  const std::vector<rdogm::RadarScanData> got = replayAndReceive(
      {"--dataset", (dir / "nuscenes").string(), "--scene", rdogm::test::kSceneName},
      rdogm::test::testDomain() + 1, "bridge_nuscenes_test_reader", expected.size(),
      dir / "bridge.log", exit_code);
  EXPECT_EQ(exit_code, 0) << "dogm_bridge failed: " << rdogm::test::readFile(dir / "bridge.log");

  ASSERT_EQ(got.size(), expected.size()) << "scans lost";
  for (std::size_t i = 0; i < got.size(); ++i) {
    ASSERT_EQ(got[i].timestamp_us, expected[i].timestamp_us) << "order broken at " << i;
  }
  EXPECT_EQ(got.front().detections.size(), expected.front().detections.size());
  EXPECT_EQ(got.front().sensor.id, expected.front().sensor.id);
  fs::remove_all(dir);
}

TEST(BridgeLoopback, MissingDatasetIsOneLineAndExitCodeTwo) {
  const fs::path dir = rdogm::test::makeTempDir("rdogm_bridge");
  const pid_t pid = rdogm::test::spawnProcess(
      {std::string(RDOGM_BIN_DIR) + "/dogm_bridge", "--dataset", (dir / "nope").string(),
       "--sequence", "sequence_1", "--domain", std::to_string(rdogm::test::testDomain())},
      dir / "err.log");
  EXPECT_EQ(rdogm::test::waitProcess(pid, std::chrono::seconds(30)), 2);
  std::ifstream in(dir / "err.log");
  std::string line, extra;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("dogm_bridge: ", 0), 0u) << line;
  EXPECT_NE(line.find("nope"), std::string::npos) << line;
  EXPECT_FALSE(std::getline(in, extra)) << "more than one line: " << extra;
  fs::remove_all(dir);
}

}  // namespace
