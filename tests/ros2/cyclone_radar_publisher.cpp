// A ROS 2 stand-in radar driver and localisation: Cyclone DDS (C API, idlc types from the
// project's ROS IDL, ROS 2 type names) plays one sequence of a RadarScenes-layout dataset as
// nav_msgs/Odometry on rt/odom (ROS 2 default QoS: reliable, volatile, keep last 10) and either
// sensor_msgs/PointCloud2 on rt/radar/points or radar_msgs/RadarScan on rt/radar/returns (sensor
// data QoS: best effort, volatile, keep last 5), merged in time order, paced at RATE × real time.
// Points are in the sensor frame (frame_id radar_<id>) with the raw range rate; the cloud layout
// is x, y, z, radial_speed, rcs (FLOAT32) in a 24-byte point step, as smartmicro's driver names it.
// Usage: cyclone_radar_publisher DOMAIN DATASET SEQUENCE points|returns RATE
// Waits (up to 30 s) for a matched reader on both topics; exits 0 after the last message.
#include <dds/dds.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "nav_msgs/msg/Odometry.h"
#include "radar_msgs/msg/RadarScan.h"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "sensor_msgs/msg/PointCloud2.h"

namespace {

builtin_interfaces_msg_Time rosTime(std::int64_t t_us) {
  builtin_interfaces_msg_Time t;
  std::int64_t sec = t_us / 1000000, rem = t_us % 1000000;
  if (rem < 0) {
    rem += 1000000;
    --sec;
  }
  t.sec = static_cast<int32_t>(sec);
  t.nanosec = static_cast<uint32_t>(rem * 1000);
  return t;
}

dds_entity_t makeWriter(dds_entity_t participant, const dds_topic_descriptor_t* base,
                        const char* ros2_type, const char* topic_name, bool sensor_data,
                        std::unique_ptr<dds_topic_descriptor_t>& desc) {
  desc = std::make_unique<dds_topic_descriptor_t>(*base);
  desc->m_typename = ros2_type;  // idlc names types without the ROS 2 "dds_" infix
  const dds_entity_t topic =
      dds_create_topic(participant, desc.get(), topic_name, nullptr, nullptr);
  if (topic < 0) return topic;
  dds_qos_t* qos = dds_create_qos();
  if (sensor_data) {
    dds_qset_reliability(qos, DDS_RELIABILITY_BEST_EFFORT, 0);
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 5);
  } else {
    dds_qset_reliability(qos, DDS_RELIABILITY_RELIABLE, DDS_SECS(1));
    dds_qset_history(qos, DDS_HISTORY_KEEP_LAST, 10);
  }
  dds_qset_durability(qos, DDS_DURABILITY_VOLATILE);
  const dds_entity_t writer = dds_create_writer(participant, topic, qos, nullptr);
  dds_delete_qos(qos);
  return writer;
}

bool waitMatched(dds_entity_t writer, double timeout_s) {
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  while (std::chrono::steady_clock::now() < deadline) {
    dds_publication_matched_status_t st;
    if (dds_get_publication_matched_status(writer, &st) == DDS_RETCODE_OK && st.current_count > 0) {
      return true;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  return false;
}

void putF32(std::uint8_t* p, float v) { std::memcpy(p, &v, 4); }

}  // namespace

int main(int argc, char** argv) {
  if (argc != 6) {
    std::fprintf(stderr, "usage: %s DOMAIN DATASET SEQUENCE points|returns RATE\n", argv[0]);
    return 2;
  }
  const auto domain = static_cast<dds_domainid_t>(std::atoi(argv[1]));
  const std::string mode = argv[4];
  const double rate = std::atof(argv[5]);
  if ((mode != "points" && mode != "returns") || !(rate > 0.0)) {
    std::fprintf(stderr, "bad mode or rate\n");
    return 2;
  }
  namespace rs = rdogm::radarscenes;
  std::vector<rs::ScanRecord> scans;
  std::vector<rs::OdometrySample> odometry;
  try {
    const auto ds = rs::Dataset::open(argv[2]);
    auto reader = rs::SequenceReader::open(ds, argv[3]);
    rs::ScanRecord rec;
    while (reader.next(rec)) scans.push_back(rec);
    odometry = reader.odometry();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "cyclone_radar_publisher: %s\n", e.what());
    return 2;
  }

  const dds_entity_t participant = dds_create_participant(domain, nullptr, nullptr);
  if (participant < 0) {
    std::fprintf(stderr, "dds_create_participant: %s\n", dds_strretcode(-participant));
    return 2;
  }
  std::unique_ptr<dds_topic_descriptor_t> odom_desc, radar_desc;  // outlive the topics
  const dds_entity_t odom_writer =
      makeWriter(participant, &nav_msgs_msg_Odometry_desc, "nav_msgs::msg::dds_::Odometry_",
                 "rt/odom", false, odom_desc);
  const dds_entity_t radar_writer =
      mode == "points"
          ? makeWriter(participant, &sensor_msgs_msg_PointCloud2_desc,
                       "sensor_msgs::msg::dds_::PointCloud2_", "rt/radar/points", true, radar_desc)
          : makeWriter(participant, &radar_msgs_msg_RadarScan_desc,
                       "radar_msgs::msg::dds_::RadarScan_", "rt/radar/returns", true, radar_desc);
  if (odom_writer < 0 || radar_writer < 0) {
    std::fprintf(stderr, "cannot create the writers\n");
    return 2;
  }
  if (!waitMatched(odom_writer, 30.0) || !waitMatched(radar_writer, 30.0)) {
    std::fprintf(stderr, "cyclone_radar_publisher: no reader matched within 30 s\n");
    return 1;
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(300));  // reader-side matching too

  char odom_frame[] = "odom", child_frame[] = "base_link";
  char fx[] = "x", fy[] = "y", fz[] = "z", fv[] = "radial_speed", fr[] = "rcs";
  sensor_msgs_msg_PointField fields[5] = {};
  char* names[5] = {fx, fy, fz, fv, fr};
  for (int i = 0; i < 5; ++i) {
    fields[i].name = names[i];
    fields[i].offset = static_cast<uint32_t>(4 * i);
    fields[i].datatype = 7;  // FLOAT32
    fields[i].count = 1;
  }
  constexpr uint32_t kPointStep = 24;  // 20 bytes of fields + 4 bytes padding
  std::vector<std::uint8_t> cloud_data;
  std::vector<radar_msgs_msg_RadarReturn> returns;

  const std::int64_t t0 = std::min(scans.empty() ? 0 : scans.front().scan.timestamp_us,
                                   odometry.empty() ? 0 : odometry.front().timestamp_us);
  const auto wall0 = std::chrono::steady_clock::now();
  auto pace = [&](std::int64_t t_us) {
    const auto due = wall0 + std::chrono::duration_cast<std::chrono::steady_clock::duration>(
                                 std::chrono::duration<double>((t_us - t0) * 1e-6 / rate));
    std::this_thread::sleep_until(due);
  };
  std::size_t oi = 0, si = 0, sent_odom = 0, sent_radar = 0;
  while (oi < odometry.size() || si < scans.size()) {
    const bool odom_next =
        si >= scans.size() ||
        (oi < odometry.size() && odometry[oi].timestamp_us <= scans[si].scan.timestamp_us);
    if (odom_next) {
      const auto& o = odometry[oi++];
      pace(o.timestamp_us);
      nav_msgs_msg_Odometry m;
      std::memset(&m, 0, sizeof m);
      m.header.stamp = rosTime(o.timestamp_us);
      m.header.frame_id = odom_frame;
      m.child_frame_id = child_frame;
      m.pose.pose.position.x = o.x_seq_m;
      m.pose.pose.position.y = o.y_seq_m;
      m.pose.pose.orientation.z = std::sin(o.yaw_seq_rad / 2);
      m.pose.pose.orientation.w = std::cos(o.yaw_seq_rad / 2);
      m.twist.twist.linear.x = o.vx_mps;
      m.twist.twist.angular.z = o.yaw_rate_rps;
      if (dds_write(odom_writer, &m) == DDS_RETCODE_OK) ++sent_odom;
      continue;
    }
    const rdogm::RadarScanData& s = scans[si++].scan;
    pace(s.timestamp_us);
    std::string frame = "radar_" + std::to_string(s.sensor.id);
    if (mode == "points") {
      cloud_data.assign(s.detections.size() * kPointStep, 0);
      for (std::size_t k = 0; k < s.detections.size(); ++k) {
        const auto& d = s.detections[k];
        std::uint8_t* p = cloud_data.data() + k * kPointStep;
        putF32(p + 0, static_cast<float>(d.range_m * std::cos(d.azimuth_rad)));
        putF32(p + 4, static_cast<float>(d.range_m * std::sin(d.azimuth_rad)));
        putF32(p + 8, 0.0f);
        putF32(p + 12, static_cast<float>(d.range_rate_mps));
        putF32(p + 16, static_cast<float>(d.rcs_dbsm));
      }
      sensor_msgs_msg_PointCloud2 c;
      std::memset(&c, 0, sizeof c);
      c.header.stamp = rosTime(s.timestamp_us);
      c.header.frame_id = frame.data();
      c.height = 1;
      c.width = static_cast<uint32_t>(s.detections.size());
      c.fields._buffer = fields;
      c.fields._length = c.fields._maximum = 5;
      c.is_bigendian = false;
      c.point_step = kPointStep;
      c.row_step = kPointStep * c.width;
      c.data._buffer = cloud_data.data();
      c.data._length = c.data._maximum = static_cast<uint32_t>(cloud_data.size());
      c.is_dense = true;
      if (dds_write(radar_writer, &c) == DDS_RETCODE_OK) ++sent_radar;
    } else {
      returns.resize(s.detections.size());
      for (std::size_t k = 0; k < s.detections.size(); ++k) {
        const auto& d = s.detections[k];
        returns[k].range = static_cast<float>(d.range_m);
        returns[k].azimuth = static_cast<float>(d.azimuth_rad);
        returns[k].elevation = 0.0f;
        returns[k].doppler_velocity = static_cast<float>(d.range_rate_mps);
        returns[k].amplitude = static_cast<float>(d.rcs_dbsm);
      }
      radar_msgs_msg_RadarScan r;
      std::memset(&r, 0, sizeof r);
      r.header.stamp = rosTime(s.timestamp_us);
      r.header.frame_id = frame.data();
      r.returns._buffer = returns.data();
      r.returns._length = r.returns._maximum = static_cast<uint32_t>(returns.size());
      if (dds_write(radar_writer, &r) == DDS_RETCODE_OK) ++sent_radar;
    }
  }
  std::this_thread::sleep_for(std::chrono::milliseconds(500));
  std::printf("sent odometry %zu radar %zu\n", sent_odom, sent_radar);
  std::fflush(stdout);
  dds_delete(participant);
  return 0;
}
