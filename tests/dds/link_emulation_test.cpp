// The link emulation of rdogm_dds (RDOGM_DDS_LINK_EMULATION, docs/dds.md "Across ECUs"): a
// reliable stream over an emulated lossy, delayed link loses nothing, every sample arrives no
// sooner than the delay, and the share of datagrams dropped is near the configured loss. Bad
// values are refused naming the part.
#include <gtest/gtest.h>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <cstdlib>
#include <mutex>
#include <thread>
#include <vector>

#include "dds_test_util.hpp"
#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/link_emulation.hpp"
#include "rdogm/dds/participant.hpp"

namespace {

using GridType = nav_msgs::msg::OccupancyGridPubSubType;
using Clock = std::chrono::steady_clock;

TEST(LinkEmulation, ParsesItsSpecAndRefusesBadParts) {
  const rdogm::dds::LinkEmulation l = rdogm::dds::parseLinkEmulation("delay_ms=2,loss=0.01,seed=7");
  EXPECT_DOUBLE_EQ(l.loss, 0.01);
  EXPECT_DOUBLE_EQ(l.delay_s, 0.002);
  EXPECT_EQ(l.seed, 7u);
  EXPECT_DOUBLE_EQ(rdogm::dds::parseLinkEmulation("").loss, 0.0);
  EXPECT_EQ(rdogm::dds::parseLinkEmulation("mtu=9000").mtu_bytes, 9000);
  // Per-frame loss: a datagram is lost when one of its IPv4 fragments is (1480 bytes each at
  // MTU 1500): 1 % per frame is 1 % for a small datagram and 36 % for a 64 KB one.
  rdogm::dds::LinkEmulation one;
  one.loss = 0.01;
  EXPECT_NEAR(rdogm::dds::datagramLoss(one, 1000), 0.01, 1e-12);
  EXPECT_NEAR(rdogm::dds::datagramLoss(one, 1472), 0.01, 1e-12);
  EXPECT_NEAR(rdogm::dds::datagramLoss(one, 1473), 1.0 - 0.99 * 0.99, 1e-12);
  EXPECT_NEAR(rdogm::dds::datagramLoss(one, 65000), 1.0 - std::pow(0.99, 44), 1e-12);
  for (const char* bad :
       {"loss=1", "loss=-0.1", "loss=x", "delay_ms=", "jitter=1", "loss", "mtu=100"}) {
    try {
      rdogm::dds::parseLinkEmulation(bad);
      ADD_FAILURE() << bad << " accepted";
    } catch (const rdogm::dds::DdsError& e) {
      EXPECT_NE(std::string(e.what()).find("RDOGM_DDS_LINK_EMULATION"), std::string::npos);
    }
  }
}

TEST(LinkEmulation, ReliableStreamOverALossyDelayedLinkLosesNothingAndIsDelayed) {
  eprosima::fastrtps::LibrarySettingsAttributes lib;
  lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);
  ASSERT_EQ(setenv("RDOGM_DDS_LINK_EMULATION", "loss=0.01,delay_ms=20,seed=3", 1), 0);

  rdogm::dds::ParticipantOptions o;
  o.domain_id = rdogm::test::testDomain();
  o.profiles_file = rdogm::test::profile("loopback_udp.xml");
  o.name = "link_writer";
  rdogm::dds::Participant writer_participant(o);
  o.name = "link_reader";
  rdogm::dds::Participant reader_participant(o);
  rdogm::dds::TopicQos qos;
  qos.keep_all = true;
  qos.depth = 1000;
  constexpr int kSamples = 200;
  std::mutex mutex;
  std::vector<Clock::time_point> sent(kSamples), got(kSamples);
  std::vector<int> count(kSamples, 0);
  rdogm::dds::Reader<GridType> reader(reader_participant, "rt/test/link", qos,
                                      [&](const nav_msgs::msg::OccupancyGrid& g) {
                                        std::lock_guard<std::mutex> lock(mutex);
                                        const int k = g.header().stamp().sec();
                                        if (k >= 0 && k < kSamples && count[k]++ == 0) {
                                          got[k] = Clock::now();
                                        }
                                      });
  rdogm::dds::Writer<GridType> writer(writer_participant, "rt/test/link", qos);
  ASSERT_TRUE(writer.waitForMatch(1, rdogm::test::kMatchTimeout));
  ASSERT_TRUE(reader.waitForMatch(1, rdogm::test::kMatchTimeout));
  nav_msgs::msg::OccupancyGrid g;
  g.info().width(100);
  g.info().height(100);
  g.data(std::vector<std::int8_t>(10000, 50));
  for (int k = 0; k < kSamples; ++k) {
    g.header().stamp().sec(k);
    {
      std::lock_guard<std::mutex> lock(mutex);
      sent[k] = Clock::now();
    }
    ASSERT_TRUE(writer.write(g));
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  ASSERT_TRUE(writer.waitForAcknowledgments(std::chrono::seconds(30)));
  std::this_thread::sleep_for(std::chrono::milliseconds(200));
  std::lock_guard<std::mutex> lock(mutex);
  int received = 0;
  double min_ms = 1e9;
  for (int k = 0; k < kSamples; ++k) {
    if (count[k] == 0) continue;
    ++received;
    min_ms = std::min(min_ms, std::chrono::duration<double, std::milli>(got[k] - sent[k]).count());
  }
  EXPECT_EQ(received, kSamples) << "reliable delivery over the lossy link";
  EXPECT_GE(min_ms, 20.0) << "no sample arrives before the link's delay";
  const rdogm::dds::LinkEmulationCounters c = rdogm::dds::linkEmulationCounters();
  ASSERT_GE(c.received, static_cast<std::uint64_t>(kSamples));
  const double share = static_cast<double>(c.dropped) / static_cast<double>(c.received);
  std::printf("[ numbers  ] %llu datagrams, %llu dropped (%.1f %%), first sample after %.1f ms\n",
              static_cast<unsigned long long>(c.received),
              static_cast<unsigned long long>(c.dropped), 100.0 * share, min_ms);
  EXPECT_GT(share, 0.01);
  EXPECT_LT(share, 0.12);
  unsetenv("RDOGM_DDS_LINK_EMULATION");
}

}  // namespace
