// An independent DDS peer: Cyclone DDS (C API, types from idlc on the same ROS IDL) reading
// nav_msgs/OccupancyGrid on rt/dogm/occupancy with the ROS 2 type name, as rmw_cyclonedds would.
// Usage: cyclone_occupancy_reader DOMAIN TIMEOUT_S. Prints the sample's fields and exits 0 when one
// arrived, 1 on timeout, 2 on setup errors.
#include <dds/dds.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <thread>

#include "nav_msgs/msg/OccupancyGrid.h"

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: %s DOMAIN TIMEOUT_S\n", argv[0]);
    return 2;
  }
  const dds_domainid_t domain = static_cast<dds_domainid_t>(std::atoi(argv[1]));
  const double timeout_s = std::atof(argv[2]);

  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  // idlc names the type without the ROS 2 "dds_" infix: use the ROS 2 name on the wire.
  dds_topic_descriptor_t desc = nav_msgs_msg_OccupancyGrid_desc;
  desc.m_typename = "nav_msgs::msg::dds_::OccupancyGrid_";
  const dds_entity_t topic = dds_create_topic(participant, &desc, "rt/dogm/occupancy", nullptr,
                                              nullptr);
  if (topic < 0) {
    std::fprintf(stderr, "dds_create_topic: %s\n", dds_strretcode(-topic));
    return 2;
  }
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, DDS_DURABILITY_TRANSIENT_LOCAL);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 1);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  if (reader < 0) {
    std::fprintf(stderr, "dds_create_reader: %s\n", dds_strretcode(-reader));
    return 2;
  }

  void* samples[1] = {nullptr};
  dds_sample_info_t infos[1];
  const auto deadline =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int rc = 1;
  while (std::chrono::steady_clock::now() < deadline) {
    const dds_return_t n = dds_take(reader, samples, infos, 1, 1);
    if (n > 0 && infos[0].valid_data) {
      const auto* g = static_cast<const nav_msgs_msg_OccupancyGrid*>(samples[0]);
      std::printf("type=%s frame_id=%s stamp=%d.%09u resolution=%.3f width=%u height=%u "
                  "origin=%.3f,%.3f,%.3f data=",
                  desc.m_typename, g->header.frame_id, g->header.stamp.sec,
                  g->header.stamp.nanosec, static_cast<double>(g->info.resolution),
                  g->info.width, g->info.height, g->info.origin.position.x,
                  g->info.origin.position.y, g->info.origin.orientation.w);
      for (uint32_t i = 0; i < g->data._length; ++i) {
        std::printf("%s%d", i ? "," : "", static_cast<int>(g->data._buffer[i]));
      }
      std::printf("\n");
      std::fflush(stdout);
      dds_return_loan(reader, samples, n);
      rc = 0;
      break;
    }
    if (n > 0) dds_return_loan(reader, samples, n);
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  dds_delete(participant);
  return rc;
}
