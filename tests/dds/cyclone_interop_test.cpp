// Cross-vendor: a Cyclone DDS reader (another process, types from idlc) receives a Fast DDS
// nav_msgs/OccupancyGrid on rt/dogm/occupancy with the ROS 2 type name, content checked. This is
// what a ROS 2 node on rmw_cyclonedds sees.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>

#include "dds_test_util.hpp"
#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/topics.hpp"

namespace {

TEST(CycloneInterop, CycloneReaderReceivesFastDdsOccupancyGrid) {
  const int domain = rdogm::test::testDomain();
  const std::string out_path = std::string(::testing::TempDir()) + "cyclone_reader_out.txt";
  const std::string domain_arg = std::to_string(domain);
  // Cyclone pinned to loopback, unicast discovery of 127.0.0.1 (participant indices 0..20).
  const std::string uri =
      "<CycloneDDS><Domain><General><Interfaces><NetworkInterface name=\"lo\"/></Interfaces>"
      "</General><Discovery><ParticipantIndex>auto</ParticipantIndex>"
      "<MaxAutoParticipantIndex>20</MaxAutoParticipantIndex><Peers><Peer address=\"127.0.0.1\"/>"
      "</Peers></Discovery></Domain></CycloneDDS>";
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    setenv("CYCLONEDDS_URI", uri.c_str(), 1);
    if (!freopen(out_path.c_str(), "w", stdout)) _exit(3);
    const std::string exe = std::string(RDOGM_TEST_BIN_DIR) + "/cyclone_occupancy_reader";
    execl(exe.c_str(), "cyclone_occupancy_reader", domain_arg.c_str(), "20",
          static_cast<char*>(nullptr));
    _exit(127);
  }

  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.profiles_file = rdogm::test::profile("loopback_udp.xml");  // UDP: SHM is Fast-DDS-only
  o.name = "fastdds_occupancy_writer";
  rdogm::dds::Participant participant(o);
  rdogm::dds::Writer<nav_msgs::msg::OccupancyGridPubSubType> writer(
      participant, rdogm::dds::topics::kOccupancy, rdogm::dds::topics::occupancyQos());
  ASSERT_TRUE(writer.waitForMatch(1, std::chrono::seconds(20))) << "Cyclone reader never matched";
  nav_msgs::msg::OccupancyGrid g;
  g.header().stamp().sec(42);
  g.header().stamp().nanosec(7);
  g.header().frame_id("odom");
  g.info().resolution(0.2f);
  g.info().width(3);
  g.info().height(2);
  g.info().origin().position().x(-50.0);
  g.info().origin().position().y(25.5);
  g.info().origin().orientation().w(1.0);
  g.data({-1, 0, 100, 55, -1, 3});
  ASSERT_TRUE(writer.write(g));

  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  ASSERT_EQ(WEXITSTATUS(status), 0) << "Cyclone reader got nothing";
  writer.waitForAcknowledgments(std::chrono::seconds(2));
  std::ifstream in(out_path);
  std::stringstream ss;
  ss << in.rdbuf();
  EXPECT_EQ(ss.str(),
            "type=nav_msgs::msg::dds_::OccupancyGrid_ frame_id=odom stamp=42.000000007 "
            "resolution=0.200 width=3 height=2 origin=-50.000,25.500,1.000 data=-1,0,100,55,-1,3\n");
}

}  // namespace
