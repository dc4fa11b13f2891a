// A ROS 2 stand-in subscriber: Cyclone DDS (C API, idlc types from the project's ROS IDL, ROS 2
// type names) on rt/dogm/occupancy (nav_msgs/OccupancyGrid) and rt/static_map/octomap
// (octomap_msgs/Octomap), both reliable + transient local + keep last 1, as rmw_cyclonedds
// subscribes to maps, and rt/dogm/markers (visualization_msgs/MarkerArray, reliable, volatile,
// keep last 10). Every grid received goes to OUT_DIR/occupancy_<n>.bin (raw int8 cells) with
// one line in OUT_DIR/occupancy.txt: "n sec nanosec frame_id resolution width height origin_x
// origin_y"; every octomap to one line in OUT_DIR/octomap.txt: "sec nanosec frame_id binary id
// resolution bytes"; every marker array to one line in OUT_DIR/markers.txt: "sec nanosec count
// first_action" then " type:action:ns:x:y:sx:sy" per marker. Runs until SIGTERM/SIGINT or
// TIMEOUT_S; exits 0 if at least one grid arrived. Usage: cyclone_ros2_subscriber DOMAIN TIMEOUT_S
// OUT_DIR
#include <dds/dds.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <memory>
#include <string>
#include <thread>

#include "nav_msgs/msg/OccupancyGrid.h"
#include "octomap_msgs/msg/Octomap.h"
#include "visualization_msgs/msg/MarkerArray.h"

namespace {

volatile std::sig_atomic_t g_stop = 0;
void onSignal(int) { g_stop = 1; }

dds_entity_t mapReader(dds_entity_t participant, const dds_topic_descriptor_t* base,
                       const char* ros2_type, const char* topic_name,
                       std::unique_ptr<dds_topic_descriptor_t>& desc, bool map = true) {
  desc = std::make_unique<dds_topic_descriptor_t>(*base);
  desc->m_typename = ros2_type;  // idlc names types without the ROS 2 "dds_" infix
  const dds_entity_t topic =
      dds_create_topic(participant, desc.get(), topic_name, nullptr, nullptr);
  if (topic < 0) return topic;
  dds_qos_t* qos = dds_create_qos();
  dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
  dds_qset_durability(qos, map ? DDS_DURABILITY_TRANSIENT_LOCAL : DDS_DURABILITY_VOLATILE);
  dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, map ? 1 : 10);
  const dds_entity_t reader = dds_create_reader(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  return reader;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 4) {
    std::fprintf(stderr, "usage: %s DOMAIN TIMEOUT_S OUT_DIR\n", argv[0]);
    return 2;
  }
  std::signal(SIGTERM, onSignal);
  std::signal(SIGINT, onSignal);
  const auto domain = static_cast<dds_domainid_t>(std::atoi(argv[1]));
  const double timeout_s = std::atof(argv[2]);
  const std::string out_dir = argv[3];

  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  std::unique_ptr<dds_topic_descriptor_t> grid_desc, octomap_desc,
      markers_desc;  // outlive the topics
  const dds_entity_t grid_reader =
      mapReader(participant, &nav_msgs_msg_OccupancyGrid_desc,
                "nav_msgs::msg::dds_::OccupancyGrid_", "rt/dogm/occupancy", grid_desc);
  const dds_entity_t octomap_reader =
      mapReader(participant, &octomap_msgs_msg_Octomap_desc, "octomap_msgs::msg::dds_::Octomap_",
                "rt/static_map/octomap", octomap_desc);
  const dds_entity_t markers_reader = mapReader(
      participant, &visualization_msgs_msg_MarkerArray_desc,
      "visualization_msgs::msg::dds_::MarkerArray_", "rt/dogm/markers", markers_desc, false);
  if (grid_reader < 0 || octomap_reader < 0 || markers_reader < 0) {
    std::fprintf(stderr, "cannot create the readers\n");
    return 2;
  }
  std::FILE* grid_index = std::fopen((out_dir + "/occupancy.txt").c_str(), "w");
  std::FILE* octomap_index = std::fopen((out_dir + "/octomap.txt").c_str(), "w");
  std::FILE* markers_index = std::fopen((out_dir + "/markers.txt").c_str(), "w");
  if (grid_index == nullptr || octomap_index == nullptr || markers_index == nullptr) {
    std::fprintf(stderr, "cannot write into %s\n", out_dir.c_str());
    return 2;
  }

  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  int grids = 0, octomaps = 0, marker_arrays = 0;
  void* samples[1] = {nullptr};
  dds_sample_info_t infos[1];
  while (!g_stop && std::chrono::steady_clock::now() < deadline) {
    bool any = false;
    dds_return_t n = dds_take(grid_reader, samples, infos, 1, 1);
    if (n > 0) {
      if (infos[0].valid_data) {
        const auto* g = static_cast<const nav_msgs_msg_OccupancyGrid*>(samples[0]);
        const std::string path = out_dir + "/occupancy_" + std::to_string(grids) + ".bin";
        if (std::FILE* f = std::fopen(path.c_str(), "wb")) {
          std::fwrite(g->data._buffer, 1, g->data._length, f);
          std::fclose(f);
        }
        std::fprintf(grid_index, "%d %d %u %s %.6f %u %u %.6f %.6f\n", grids, g->header.stamp.sec,
                     g->header.stamp.nanosec, g->header.frame_id,
                     static_cast<double>(g->info.resolution), g->info.width, g->info.height,
                     g->info.origin.position.x, g->info.origin.position.y);
        std::fflush(grid_index);
        ++grids;
      }
      dds_return_loan(grid_reader, samples, n);
      any = true;
    }
    n = dds_take(octomap_reader, samples, infos, 1, 1);
    if (n > 0) {
      if (infos[0].valid_data) {
        const auto* m = static_cast<const octomap_msgs_msg_Octomap*>(samples[0]);
        std::fprintf(octomap_index, "%d %u %s %d %s %.6f %u\n", m->header.stamp.sec,
                     m->header.stamp.nanosec, m->header.frame_id, m->binary ? 1 : 0, m->id,
                     m->resolution, m->data._length);
        std::fflush(octomap_index);
        ++octomaps;
      }
      dds_return_loan(octomap_reader, samples, n);
      any = true;
    }
    n = dds_take(markers_reader, samples, infos, 1, 1);
    if (n > 0) {
      if (infos[0].valid_data) {
        const auto* a = static_cast<const visualization_msgs_msg_MarkerArray*>(samples[0]);
        const uint32_t count = a->markers._length;
        const visualization_msgs_msg_Marker* m = a->markers._buffer;
        std::fprintf(markers_index, "%d %u %u %d", count ? m[0].header.stamp.sec : 0,
                     count ? m[0].header.stamp.nanosec : 0u, count, count ? m[0].action : -1);
        for (uint32_t i = 0; i < count; ++i) {
          std::fprintf(markers_index, " %d:%d:%s:%.3f:%.3f:%.3f:%.3f", m[i].type, m[i].action,
                       m[i].ns[0] ? m[i].ns : "-", m[i].pose.position.x, m[i].pose.position.y,
                       m[i].scale.x, m[i].scale.y);
        }
        std::fprintf(markers_index, "\n");
        std::fflush(markers_index);
        ++marker_arrays;
      }
      dds_return_loan(markers_reader, samples, n);
      any = true;
    }
    if (!any) std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  std::fclose(grid_index);
  std::fclose(octomap_index);
  std::fclose(markers_index);
  std::fprintf(stderr, "cyclone_ros2_subscriber: %d grids, %d octomaps, %d marker arrays\n", grids,
               octomaps, marker_arrays);
  dds_delete(participant);
  return grids > 0 ? 0 : 1;
}
