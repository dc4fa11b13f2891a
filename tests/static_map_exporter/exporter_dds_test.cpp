// Loopback DDS tests of the real static_map_exporter binary (a child process): grids in over
// rt/dogm/grid → rt/static_map/octomap received by a late-joining reader and decoding to the same
// tree as the file the exporter wrote; stopped with SIGTERM and restarted on the same file, it
// continues the map.
#include <fcntl.h>
#include <gtest/gtest.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>

#include "../dds/dds_test_util.hpp"
#include "grid_helpers.hpp"
#include "octomap_msgs/msg/OctomapPubSubTypes.h"
#include "rdogm/convert/convert.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm_msgs/msg/DynamicGridPubSubTypes.h"

namespace {

using GridType = rdogm_msgs::msg::DynamicGridPubSubType;
using OctomapType = octomap_msgs::msg::OctomapPubSubType;

constexpr double kRes = 0.2;
constexpr int kCells = 100;  // 20 m x 20 m window around the parked ego vehicle
constexpr int kGrids = 30;
constexpr auto kPeriod = std::chrono::milliseconds(50);

std::string tmpPath(const std::string& name) {
  return "/tmp/rdogm_static_map_dds_" + std::to_string(::getpid()) + "_" + name;
}

/// Starts the exporter; its output goes to `log`.
pid_t startExporter(const std::string& out, int domain, const std::string& log) {
  const std::string bin = std::string(RDOGM_BIN_DIR) + "/static_map_exporter";
  const std::string dom = std::to_string(domain);
  const std::string prof = rdogm::test::profile("loopback_udp.xml");
  const pid_t pid = ::fork();
  if (pid == 0) {
    const int fd = ::open(log.c_str(), O_WRONLY | O_CREAT | O_APPEND, 0644);
    if (fd >= 0) {
      ::dup2(fd, STDOUT_FILENO);
      ::dup2(fd, STDERR_FILENO);
    }
    ::execl(bin.c_str(), "static_map_exporter", "--out", out.c_str(), "--domain", dom.c_str(),
            "--profiles", prof.c_str(), "--save-period", "1", static_cast<char*>(nullptr));
    _exit(127);
  }
  return pid;
}

/// SIGTERM, then the exit code (or -1 when it did not exit within 20 s, after a SIGKILL).
int stopExporter(pid_t pid) {
  ::kill(pid, SIGTERM);
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  int status = 0;
  while (std::chrono::steady_clock::now() < deadline) {
    if (::waitpid(pid, &status, WNOHANG) == pid) {
      return WIFEXITED(status) ? WEXITSTATUS(status) : -1;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  ::kill(pid, SIGKILL);
  ::waitpid(pid, &status, 0);
  return -1;
}

std::string readLog(const std::string& log) {
  std::ifstream f(log);
  std::stringstream s;
  s << f.rdbuf();
  return s.str();
}

/// A wall along x at y = wall_y (x in [-5, 5) m); the cells between the ego vehicle and the wall
/// are free, the rest unknown.
rdogm::GridSnapshot wallGrid(double wall_y, std::int64_t t_us) {
  rdogm::GridSnapshot g = rdogm::test::makeEgoGrid(kCells, kRes, 0.0, 0.0, t_us);
  for (int row = 0; row < g.height; ++row) {
    for (int col = 0; col < g.width; ++col) {
      const double x = rdogm::test::cellCentreX(g, col), y = rdogm::test::cellCentreY(g, row);
      const bool between = wall_y > 0 ? (y > 0 && y < wall_y) : (y < 0 && y > wall_y + kRes);
      if (x >= -5.0 && x < 5.0 && y >= wall_y && y < wall_y + kRes) {
        rdogm::test::setCell(g, col, row, rdogm::test::CellState::kStatic, 0.85f);
      } else if (between) {
        rdogm::test::setCell(g, col, row, rdogm::test::CellState::kFree, 0.9f);
      }
    }
  }
  return g;
}

void publishWall(rdogm::dds::Writer<GridType>& writer, double wall_y, std::int64_t t0_us) {
  ASSERT_TRUE(writer.waitForMatch(1, std::chrono::seconds(20))) << "exporter did not match";
  rdogm_msgs::msg::DynamicGrid msg;
  for (int k = 0; k < kGrids; ++k) {
    rdogm::convert::toMsg(wallGrid(wall_y, t0_us + k * 50000), msg);
    ASSERT_TRUE(writer.write(msg));
    std::this_thread::sleep_for(kPeriod);
  }
  ASSERT_TRUE(writer.waitForAcknowledgments(std::chrono::seconds(10)));
}

double wallRecall(const octomap::OcTree& t, double wall_y) {
  int hit = 0, all = 0;
  for (double x = -5.0 + 0.5 * kRes; x < 5.0; x += kRes) {
    ++all;
    hit += rdogm::test::columnOccupied(t, x, wall_y + 0.5 * kRes, 0.0, 2.0);
  }
  return static_cast<double>(hit) / all;
}

/// Decodes a binary Octomap message as a ROS 2 consumer would.
bool decode(const octomap_msgs::msg::Octomap& m, octomap::OcTree& out) {
  if (!m.binary() || m.id() != "OcTree") return false;
  std::istringstream in(
      std::string(reinterpret_cast<const char*>(m.data().data()), m.data().size()));
  out.setResolution(m.resolution());
  out.readBinaryData(in);
  return true;
}

rdogm::dds::ParticipantOptions participantOptions(int domain) {
  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.profiles_file = rdogm::test::profile("loopback_udp.xml");
  o.name = "static_map_test";
  return o;
}

TEST(StaticMapExporterDds, LateJoinerGetsTheMapAndItDecodesToTheExportersTree) {
  const int domain = rdogm::test::testDomain();
  const std::string out = tmpPath("late.bt"), log = tmpPath("late.log");
  std::remove(out.c_str());
  const pid_t pid = startExporter(out, domain, log);
  ASSERT_GT(pid, 0);
  rdogm::dds::Participant participant(participantOptions(domain));
  rdogm::dds::Writer<GridType> writer(participant, rdogm::dds::topics::kGrid,
                                      rdogm::dds::topics::gridWriterQos());
  publishWall(writer, 5.0, 1'000'000);
  std::this_thread::sleep_for(std::chrono::milliseconds(2500));  // > one 1 Hz publish period

  // Joins after the map was published: transient local hands it the last one.
  rdogm::dds::Reader<OctomapType> reader(participant, rdogm::dds::topics::kOctomap,
                                         rdogm::dds::topics::octomapQos());
  ASSERT_TRUE(reader.waitForMatch(1, rdogm::test::kMatchTimeout));
  octomap_msgs::msg::Octomap first;
  ASSERT_TRUE(reader.takeWait(first, std::chrono::seconds(10))) << readLog(log);
  EXPECT_TRUE(first.binary());
  EXPECT_EQ(first.id(), "OcTree");
  EXPECT_DOUBLE_EQ(first.resolution(), kRes);
  EXPECT_EQ(first.header().frame_id(), "odom");
  octomap::OcTree from_first(kRes);
  ASSERT_TRUE(decode(first, from_first));
  const double recall = wallRecall(from_first, 5.0);
  std::printf("[ numbers  ] late joiner: %zu bytes of map, %zu nodes, wall recall %.4f\n",
              first.data().size(), from_first.size(), recall);
  EXPECT_GE(recall, 0.95);

  // SIGTERM: clean exit, one more map at shutdown, and the file.
  EXPECT_EQ(stopExporter(pid), 0) << readLog(log);
  octomap_msgs::msg::Octomap last = first, m;
  while (reader.takeWait(m, std::chrono::milliseconds(500))) last = m;
  octomap::OcTree from_last(kRes);
  ASSERT_TRUE(decode(last, from_last));
  octomap::OcTree from_file(0.1);
  ASSERT_TRUE(from_file.readBinary(out)) << readLog(log);
  EXPECT_EQ(rdogm::test::sameTree(from_file, from_first), "");
  EXPECT_EQ(rdogm::test::sameTree(from_file, from_last), "");
  const std::string text = readLog(log);
  EXPECT_NE(text.find("grids 30 received"), std::string::npos) << text;
  std::remove(out.c_str());
  std::remove(log.c_str());
}

TEST(StaticMapExporterDds, RestartedOnTheSameFileContinuesTheMap) {
  const int domain = rdogm::test::testDomain() + 1;
  const std::string out = tmpPath("restart.bt"), log = tmpPath("restart.log");
  std::remove(out.c_str());
  rdogm::dds::Participant participant(participantOptions(domain));
  rdogm::dds::Writer<GridType> writer(participant, rdogm::dds::topics::kGrid,
                                      rdogm::dds::topics::gridWriterQos());
  {  // run 1: a wall north of the ego vehicle
    const pid_t pid = startExporter(out, domain, log);
    ASSERT_GT(pid, 0);
    publishWall(writer, 5.0, 1'000'000);
    ASSERT_EQ(stopExporter(pid), 0) << readLog(log);
  }
  octomap::OcTree after1(0.1);
  ASSERT_TRUE(after1.readBinary(out));
  EXPECT_GE(wallRecall(after1, 5.0), 0.95);
  ASSERT_TRUE(rdogm::dds::detail::waitUntil([&] { return writer.matchedReaders() == 0; },
                                            std::chrono::seconds(15)));
  {  // run 2 on the same file: a wall south; the north wall is out of sight (unknown cells)
    const pid_t pid = startExporter(out, domain, log);
    ASSERT_GT(pid, 0);
    // Before any new grid, the map it publishes is the one it loaded.
    rdogm::dds::Reader<OctomapType> reader(participant, rdogm::dds::topics::kOctomap,
                                           rdogm::dds::topics::octomapQos());
    octomap_msgs::msg::Octomap loaded;
    ASSERT_TRUE(reader.takeWait(loaded, std::chrono::seconds(15))) << readLog(log);
    octomap::OcTree from_loaded(kRes);
    ASSERT_TRUE(decode(loaded, from_loaded));
    EXPECT_GE(wallRecall(from_loaded, 5.0), 0.95);
    publishWall(writer, -5.0, 10'000'000);
    ASSERT_EQ(stopExporter(pid), 0) << readLog(log);
  }
  octomap::OcTree after2(0.1);
  ASSERT_TRUE(after2.readBinary(out));
  const double recall_run1 = wallRecall(after2, 5.0), recall_run2 = wallRecall(after2, -5.0);
  std::printf(
      "[ numbers  ] restart: run-1 wall recall %.4f and run-2 wall recall %.4f in the "
      "final file (%zu nodes; %zu after run 1)\n",
      recall_run1, recall_run2, after2.size(), after1.size());
  EXPECT_GE(recall_run1, 0.95);
  EXPECT_GE(recall_run2, 0.95);
  EXPECT_NE(readLog(log).find("continuing"), std::string::npos);
  std::remove(out.c_str());
  std::remove(log.c_str());
}

}  // namespace
