// dogm_bridge over loopback DDS: every scan of a simulated sequence reaches a reader, in order,
// none lost, content equal to what the RadarScenes-layout reader delivers; then exit code 0.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "../dds/dds_test_util.hpp"
#include "rdogm/convert/convert.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"

namespace fs = std::filesystem;

namespace {

fs::path makeTempDir() {
  std::string tmpl = (fs::temp_directory_path() / "rdogm_bridge_XXXXXX").string();
  return fs::path(mkdtemp(tmpl.data()));
}

pid_t spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    if (!freopen(log.c_str(), "w", stderr)) _exit(126);
    std::vector<char*> argv;
    for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

TEST(BridgeLoopback, EveryScanOfASimulatedSequenceArrivesInOrderAndIntact) {
  const fs::path dir = makeTempDir();
  const std::string bin = RDOGM_BIN_DIR;
  ASSERT_EQ(std::system((bin + "/dogm_sim --scenario crossing_vehicle --sensors paper --duration 4 "
                                "--out " + (dir / "ds").string() + " 2>/dev/null")
                            .c_str()),
            0);
  // What the reader delivers in-process: the reference.
  const auto dataset = rdogm::radarscenes::Dataset::open((dir / "ds").string());
  auto reader = rdogm::radarscenes::SequenceReader::open(dataset, "sequence_1");
  std::vector<rdogm::RadarScanData> expected;
  rdogm::radarscenes::ScanRecord rec;
  while (reader.next(rec)) expected.push_back(rec.scan);
  ASSERT_GT(expected.size(), 100u);

  const int domain = rdogm::test::testDomain();
  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.name = "bridge_test_reader";
  rdogm::dds::Participant participant(o);
  rdogm::dds::Reader<rdogm_msgs::msg::RadarScanPubSubType> scans(
      participant, rdogm::dds::topics::kRadarScan, rdogm::dds::topics::radarScanLosslessQos());

  const pid_t pid = spawn({bin + "/dogm_bridge", "--dataset", (dir / "ds").string(), "--sequence",
                           "sequence_1", "--rate", "0", "--domain", std::to_string(domain)},
                          dir / "bridge.log");
  ASSERT_GT(pid, 0);
  std::vector<rdogm::RadarScanData> got;
  rdogm_msgs::msg::RadarScan msg;
  while (got.size() < expected.size() && scans.takeWait(msg, std::chrono::seconds(20))) {
    rdogm::RadarScanData s;
    ASSERT_EQ(rdogm::convert::fromMsg(msg, s), "");
    got.push_back(s);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "dogm_bridge failed, see " << (dir / "bridge.log");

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

TEST(BridgeLoopback, MissingDatasetIsOneLineAndExitCodeTwo) {
  const fs::path dir = makeTempDir();
  const pid_t pid = spawn({std::string(RDOGM_BIN_DIR) + "/dogm_bridge", "--dataset",
                           (dir / "nope").string(), "--sequence", "sequence_1", "--domain",
                           std::to_string(rdogm::test::testDomain())},
                          dir / "err.log");
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 2);
  std::ifstream in(dir / "err.log");
  std::string line, extra;
  std::getline(in, line);
  EXPECT_EQ(line.rfind("dogm_bridge: ", 0), 0u) << line;
  EXPECT_NE(line.find("nope"), std::string::npos) << line;
  EXPECT_FALSE(std::getline(in, extra)) << "more than one line: " << extra;
  fs::remove_all(dir);
}

}  // namespace
