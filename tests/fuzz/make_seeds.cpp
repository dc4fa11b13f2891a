// Writes the CDR seeds of the message fuzz targets from a RadarScenes-layout dataset (dogm_sim
// output): used by tests/fuzz/make_corpus.sh, not by the fuzz runs.
//   make_seeds DATASET_DIR CORPUS_DIR
// CORPUS_DIR/radar_scan/scan_<k>.cdr   the first scans of sequence_1 as rdogm_msgs/RadarScan
// CORPUS_DIR/ros2_input/...            the same scans as sensor_msgs/PointCloud2 (packed float32;
//                                      float64 big-endian with padding and two rows), as
//                                      radar_msgs/RadarScan returns, and one nav_msgs/Odometry
#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstring>
#include <exception>
#include <string>
#include <vector>

#include "fuzz_util.hpp"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "radar_msgs/msg/RadarScanPubSubTypes.h"
#include "rdogm/convert/convert.hpp"
#include "rdogm/radarscenes/dataset.hpp"
#include "rdogm/radarscenes/sequence_reader.hpp"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"

namespace {

namespace fs = std::filesystem;
using rdogm::fuzz::serializeCdr;

constexpr std::uint8_t kFloat32 = 7, kFloat64 = 8;

void save(const fs::path& path, const std::vector<std::uint8_t>& bytes) {
  fs::create_directories(path.parent_path());
  rdogm::fuzz::writeFile(path, bytes.data(), bytes.size());
  std::printf("%s (%zu bytes)\n", path.string().c_str(), bytes.size());
}

std::string frameOf(const rdogm::RadarScanData& s) {
  return "radar_" + std::to_string(s.sensor.id);
}

/// The scan's detections in the sensor frame (planar) as a PointCloud2 with fields x, y, z,
/// `vr_name`, rcs of `datatype`, each `pad` bytes apart extra, in `height` rows of `row_pad`
/// padding bytes.
sensor_msgs::msg::PointCloud2 makeCloud(const rdogm::RadarScanData& s, std::uint8_t datatype,
                                        bool big_endian, const std::string& vr_name,
                                        std::uint32_t pad, std::uint32_t height,
                                        std::uint32_t row_pad) {
  const std::uint32_t size = datatype == kFloat64 ? 8 : 4;
  const char* names[] = {"x", "y", "z", vr_name.c_str(), "rcs"};
  sensor_msgs::msg::PointCloud2 c;
  c.header().stamp(rdogm::convert::toRosTime(s.timestamp_us));
  c.header().frame_id(frameOf(s));
  std::vector<sensor_msgs::msg::PointField> fields;
  for (std::uint32_t i = 0; i < 5; ++i) {
    sensor_msgs::msg::PointField f;
    f.name(names[i]);
    f.offset(i * (size + pad));
    f.datatype(datatype);
    f.count(1);
    fields.push_back(f);
  }
  c.fields(fields);
  const std::size_t n = s.detections.size() / height * height;
  c.height(height);
  c.width(static_cast<std::uint32_t>(n / height));
  c.is_bigendian(big_endian);
  c.point_step(5 * (size + pad));
  c.row_step(c.width() * c.point_step() + row_pad);
  c.is_dense(true);
  std::vector<std::uint8_t> data(static_cast<std::size_t>(c.row_step()) * height, 0xAB);
  for (std::size_t i = 0; i < n; ++i) {
    const auto& d = s.detections[i];
    const double values[5] = {d.range_m * std::cos(d.azimuth_rad),
                              d.range_m * std::sin(d.azimuth_rad), 0.0, d.range_rate_mps,
                              d.rcs_dbsm};
    std::uint8_t* p =
        data.data() + (i / c.width()) * c.row_step() + (i % c.width()) * c.point_step();
    for (int k = 0; k < 5; ++k) {
      std::uint8_t b[8];
      if (datatype == kFloat64) {
        std::memcpy(b, &values[k], 8);
      } else {
        const float v = static_cast<float>(values[k]);
        std::memcpy(b, &v, 4);
      }
      if (big_endian) std::reverse(b, b + size);  // the seed host is little endian
      std::memcpy(p + fields[k].offset(), b, size);
    }
  }
  c.data(data);
  return c;
}

radar_msgs::msg::RadarScan makeReturns(const rdogm::RadarScanData& s) {
  radar_msgs::msg::RadarScan m;
  m.header().stamp(rdogm::convert::toRosTime(s.timestamp_us));
  m.header().frame_id(frameOf(s));
  for (const auto& d : s.detections) {
    radar_msgs::msg::RadarReturn r;
    r.range(static_cast<float>(d.range_m));
    r.azimuth(static_cast<float>(d.azimuth_rad));
    r.elevation(0.0f);
    r.doppler_velocity(static_cast<float>(d.range_rate_mps));
    r.amplitude(static_cast<float>(d.rcs_dbsm));
    m.returns().push_back(r);
  }
  return m;
}

nav_msgs::msg::Odometry makeOdometry(const rdogm::RadarScanData& s) {
  nav_msgs::msg::Odometry o;
  o.header().stamp(rdogm::convert::toRosTime(s.timestamp_us));
  o.header().frame_id("odom");
  o.child_frame_id("base_link");
  o.pose().pose().position().x(s.ego.x_m);
  o.pose().pose().position().y(s.ego.y_m);
  o.pose().pose().orientation().z(std::sin(0.5 * s.ego.yaw_rad));
  o.pose().pose().orientation().w(std::cos(0.5 * s.ego.yaw_rad));
  o.twist().twist().linear().x(s.ego.vx_mps);
  o.twist().twist().angular().z(s.ego.yaw_rate_rps);
  return o;
}

}  // namespace

int main(int argc, char** argv) {
  if (argc != 3) {
    std::fprintf(stderr, "usage: make_seeds DATASET_DIR CORPUS_DIR\n");
    return 2;
  }
  try {
    const auto dataset = rdogm::radarscenes::Dataset::open(argv[1]);
    auto reader = rdogm::radarscenes::SequenceReader::open(dataset, "sequence_1");
    const fs::path out = argv[2];
    rdogm::radarscenes::ScanRecord rec;
    std::vector<rdogm::RadarScanData> scans;
    while (scans.size() < 3 && reader.next(rec)) {
      if (rec.scan.sensor.id <= 4) scans.push_back(rec.scan);  // radar_1..4 of config/sensors.yaml
    }
    for (std::size_t k = 0; k < scans.size(); ++k) {
      rdogm_msgs::msg::RadarScan msg;
      rdogm::convert::toMsg(scans[k], msg);
      save(out / "radar_scan" / ("scan_" + std::to_string(k) + ".cdr"),
           serializeCdr<rdogm_msgs::msg::RadarScanPubSubType>(msg));
    }
    const fs::path ros2 = out / "ros2_input";
    save(ros2 / "cloud_float32.cdr",
         serializeCdr<sensor_msgs::msg::PointCloud2PubSubType>(
             makeCloud(scans[0], kFloat32, false, "radial_speed", 0, 1, 0)));
    save(ros2 / "cloud_float64_big_endian.cdr",
         serializeCdr<sensor_msgs::msg::PointCloud2PubSubType>(
             makeCloud(scans[1], kFloat64, true, "doppler", 2, 2, 3)));
    save(ros2 / "returns.cdr",
         serializeCdr<radar_msgs::msg::RadarScanPubSubType>(makeReturns(scans[2])));
    save(ros2 / "odometry.cdr",
         serializeCdr<nav_msgs::msg::OdometryPubSubType>(makeOdometry(scans[0])));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "make_seeds: %s\n", e.what());
    return 2;
  }
  return 0;
}
