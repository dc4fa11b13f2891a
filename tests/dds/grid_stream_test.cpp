// A 500 x 500 DynamicGrid at 20 Hz for 10 s between two processes, once over shared memory and once
// over UDP loopback: every sample delivered, in order, intact. The topic's real QoS is used
// (reliable, volatile; the writer's and an every-grid reader's depth from rdogm/dds/topics.hpp). Latency is printed for the record, not asserted (shared,
// noisy machines: speed is measured in benchmarks).
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <cstdlib>
#include <string>
#include <chrono>
#include <thread>
#include <vector>

#include "dds_test_util.hpp"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/topics.hpp"
#include "rdogm_msgs/msg/DynamicGridPubSubTypes.h"

namespace {

constexpr int kCells = 500;
constexpr int kSamples = 200;  // 10 s at 20 Hz
constexpr auto kPeriod = std::chrono::milliseconds(50);

using GridType = rdogm_msgs::msg::DynamicGridPubSubType;

std::int64_t nowNs() {
  return std::chrono::duration_cast<std::chrono::nanoseconds>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

void makeGrid(rdogm_msgs::msg::DynamicGrid& g) {
  g.header().frame_id("odom");
  g.resolution(0.2f);
  g.width(kCells);
  g.height(kCells);
  const std::size_t n = static_cast<std::size_t>(kCells) * kCells;
  g.p_unknown().assign(n, 0);
  g.p_free().assign(n, 0);
  g.p_static().assign(n, 0);
  g.p_dynamic().assign(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    g.p_unknown()[i] = static_cast<std::uint8_t>(i % 251);
    g.p_free()[i] = static_cast<std::uint8_t>(255 - i % 251);
  }
  for (std::uint32_t k = 0; k < 3000; ++k) {
    g.vel_cells().push_back(k * 83);
    g.mean_vx().push_back(0.01f * k);
    g.mean_vy().push_back(-0.01f * k);
    g.var_vx().push_back(1.0f);
    g.var_vy().push_back(1.0f);
    g.cov_vxy().push_back(0.0f);
  }
}

/// Child process: publishes kSamples grids at 20 Hz; the sequence number travels in sensor_id and
/// the send time (steady clock, same host) in header.stamp. Exit code 0 when all were acknowledged.
int runWriter(const std::string& profiles, int domain) {
  rdogm::dds::ParticipantOptions o;
  o.domain_id = domain;
  o.profiles_file = profiles;
  o.name = "grid_stream_writer";
  rdogm::dds::Participant participant(o);
  rdogm::dds::Writer<GridType> writer(participant, rdogm::dds::topics::kGrid,
                                      rdogm::dds::topics::gridWriterQos());
  if (!writer.waitForMatch(1, std::chrono::seconds(20))) return 3;
  rdogm_msgs::msg::DynamicGrid g;
  makeGrid(g);
  auto next = std::chrono::steady_clock::now();
  for (int k = 0; k < kSamples; ++k) {
    g.sensor_id(static_cast<std::uint32_t>(k));
    g.p_dynamic()[static_cast<std::size_t>(k) * 1000] = static_cast<std::uint8_t>(k);
    const std::int64_t t = nowNs();
    g.header().stamp().sec(static_cast<std::int32_t>(t / 1000000000));
    g.header().stamp().nanosec(static_cast<std::uint32_t>(t % 1000000000));
    if (!writer.write(g)) return 4;
    next += kPeriod;
    std::this_thread::sleep_until(next);
  }
  if (!writer.waitForAcknowledgments(std::chrono::seconds(10))) return 5;
  // Stay until the reader has left, so the last heartbeat exchange is never cut short.
  rdogm::dds::detail::waitUntil([&] { return writer.matchedReaders() == 0; },
                                std::chrono::seconds(10));
  return 0;
}

void runStream(const std::string& profiles, int domain) {
  // The writer is a fresh process (this binary re-executed), never a fork of a process that already
  // ran Fast DDS threads.
  const std::string domain_arg = std::to_string(domain);
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    execl("/proc/self/exe", "grid_stream_writer", "--grid-writer", profiles.c_str(),
          domain_arg.c_str(), static_cast<char*>(nullptr));
    _exit(127);
  }
  std::vector<int> order;
  std::vector<double> latency_ms;
  bool content_ok = true;
  {
    rdogm::dds::ParticipantOptions o;
    o.domain_id = domain;
    o.profiles_file = profiles;
    o.name = "grid_stream_reader";
    rdogm::dds::Participant participant(o);
    rdogm::dds::Reader<GridType> reader(
        participant, rdogm::dds::topics::kGrid, rdogm::dds::topics::gridReaderAllQos(),
        [&](const rdogm_msgs::msg::DynamicGrid& g) {
          const std::int64_t sent = static_cast<std::int64_t>(g.header().stamp().sec()) *
                                        1000000000 +
                                    g.header().stamp().nanosec();
          latency_ms.push_back(static_cast<double>(nowNs() - sent) * 1e-6);
          const int k = static_cast<int>(g.sensor_id());
          order.push_back(k);
          const std::size_t n = static_cast<std::size_t>(kCells) * kCells;
          content_ok = content_ok && g.p_dynamic().size() == n && g.p_free().size() == n &&
                       g.p_dynamic()[static_cast<std::size_t>(k) * 1000] == k &&
                       g.p_unknown()[n - 1] == (n - 1) % 251 && g.vel_cells().size() == 3000 &&
                       g.mean_vx()[2999] == 0.01f * 2999;
        });
    ASSERT_TRUE(reader.waitForMatch(1, std::chrono::seconds(20)));
    rdogm::dds::detail::waitUntil([&] { return reader.received() >= kSamples; },
                                  std::chrono::seconds(30));
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  ASSERT_TRUE(WIFEXITED(status));
  EXPECT_EQ(WEXITSTATUS(status), 0) << "writer process failed";

  ASSERT_EQ(order.size(), static_cast<std::size_t>(kSamples)) << "samples lost";
  for (int k = 0; k < kSamples; ++k) EXPECT_EQ(order[k], k) << "out of order at " << k;
  EXPECT_TRUE(content_ok);
  std::sort(latency_ms.begin(), latency_ms.end());
  std::printf("[ latency  ] %s: median %.2f ms, p99 %.2f ms over %zu samples of %zu bytes\n",
              profiles.c_str(), latency_ms[latency_ms.size() / 2],
              latency_ms[latency_ms.size() * 99 / 100], latency_ms.size(),
              static_cast<std::size_t>(4 * kCells * kCells + 3000 * 24));
}

TEST(GridStream, FiveHundredSquareGridAt20HzOverSharedMemoryLosesNothing) {
  runStream(rdogm::test::profile("shm_only.xml"), rdogm::test::testDomain());
}

TEST(GridStream, FiveHundredSquareGridAt20HzOverUdpLoopbackLosesNothing) {
  runStream(rdogm::test::profile("loopback_udp.xml"), rdogm::test::testDomain() + 1);
}

}  // namespace

int main(int argc, char** argv) {
  if (argc == 4 && std::string(argv[1]) == "--grid-writer") {
    return runWriter(argv[2], std::atoi(argv[3]));
  }
  ::testing::InitGoogleTest(&argc, argv);
  return RUN_ALL_TESTS();
}
