// ROS 2 input: the converters (PointCloud2, radar_msgs/RadarScan, Odometry → points and ego
// samples) and the bridge core (sensors config, odometry interpolation, scan assembly with ego
// compensation, drop rules).
#include <fastdds/rtps/common/SerializedPayload.h>
#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <fstream>
#include <map>
#include <string>
#include <vector>

#include "rdogm/bridge/ros2_input.hpp"
#include "rdogm/convert/convert.hpp"
#include "rdogm/convert/ros2_input.hpp"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"

namespace {

using rdogm::RadarPoint;
using rdogm::RadarPointsInfo;

constexpr std::uint8_t kInt8 = 1, kUint8 = 2, kInt16 = 3, kUint16 = 4, kInt32 = 5, kUint32 = 6,
                       kFloat32 = 7, kFloat64 = 8;

struct FieldSpec {
  std::string name;
  std::uint32_t offset;
  std::uint8_t datatype;
};

/// Encodes `points` (values by field name) into a PointCloud2 with the given layout.
sensor_msgs::msg::PointCloud2 makeCloud(const std::vector<FieldSpec>& fields,
                                        std::uint32_t point_step, bool big_endian,
                                        const std::vector<std::map<std::string, double>>& points,
                                        std::uint32_t height = 1, std::uint32_t row_pad = 0) {
  sensor_msgs::msg::PointCloud2 c;
  c.header().frame_id("radar_1");
  c.header().stamp().sec(10);
  c.height(height);
  c.width(static_cast<std::uint32_t>(points.size() / height));
  c.is_bigendian(big_endian);
  c.point_step(point_step);
  c.row_step(c.width() * point_step + row_pad);
  std::vector<sensor_msgs::msg::PointField> pf;
  for (const auto& f : fields) {
    sensor_msgs::msg::PointField p;
    p.name(f.name);
    p.offset(f.offset);
    p.datatype(f.datatype);
    p.count(1);
    pf.push_back(p);
  }
  c.fields(pf);
  std::vector<std::uint8_t> data(c.row_step() * height, 0xAB);  // padding bytes are garbage
  for (std::size_t i = 0; i < points.size(); ++i) {
    const std::size_t row = i / c.width(), col = i % c.width();
    std::uint8_t* p = data.data() + row * c.row_step() + col * point_step;
    for (const auto& f : fields) {
      const double v = points[i].at(f.name);
      std::uint8_t b[8];
      std::size_t n = 0;
      switch (f.datatype) {
        case kInt8: {
          auto x = static_cast<std::int8_t>(v);
          std::memcpy(b, &x, n = 1);
          break;
        }
        case kUint8: {
          auto x = static_cast<std::uint8_t>(v);
          std::memcpy(b, &x, n = 1);
          break;
        }
        case kInt16: {
          auto x = static_cast<std::int16_t>(v);
          std::memcpy(b, &x, n = 2);
          break;
        }
        case kUint16: {
          auto x = static_cast<std::uint16_t>(v);
          std::memcpy(b, &x, n = 2);
          break;
        }
        case kInt32: {
          auto x = static_cast<std::int32_t>(v);
          std::memcpy(b, &x, n = 4);
          break;
        }
        case kUint32: {
          auto x = static_cast<std::uint32_t>(v);
          std::memcpy(b, &x, n = 4);
          break;
        }
        case kFloat32: {
          auto x = static_cast<float>(v);
          std::memcpy(b, &x, n = 4);
          break;
        }
        case kFloat64: {
          std::memcpy(b, &v, n = 8);
          break;
        }
      }
      if (big_endian) std::reverse(b, b + n);  // the test host is little endian
      std::memcpy(p + f.offset, b, n);
    }
  }
  c.data(data);
  return c;
}

const std::vector<std::map<std::string, double>> kPoints = {
    {{"x", 12.5}, {"y", -3.25}, {"z", 0.5}, {"radial_speed", -4.75}, {"rcs", 7.5}},
    {{"x", 40.0}, {"y", 8.0}, {"z", -1.0}, {"radial_speed", 0.125}, {"rcs", -12.0}},
    {{"x", 1.5}, {"y", 0.25}, {"z", 0.0}, {"radial_speed", 13.0}, {"rcs", 0.0}}};

std::vector<RadarPoint> parse(const sensor_msgs::msg::PointCloud2& c,
                              RadarPointsInfo* info_out = nullptr) {
  std::vector<RadarPoint> pts;
  RadarPointsInfo info;
  const std::string problem = rdogm::convert::fromPointCloud2(c, pts, info);
  EXPECT_EQ(problem, "");
  if (info_out) *info_out = info;
  return pts;
}

void expectSamePoints(const std::vector<RadarPoint>& got) {
  ASSERT_EQ(got.size(), kPoints.size());
  for (std::size_t i = 0; i < got.size(); ++i) {
    EXPECT_EQ(got[i].x_m, kPoints[i].at("x")) << i;
    EXPECT_EQ(got[i].y_m, kPoints[i].at("y")) << i;
    EXPECT_EQ(got[i].z_m, kPoints[i].at("z")) << i;
    EXPECT_EQ(got[i].range_rate_mps, kPoints[i].at("radial_speed")) << i;
    EXPECT_EQ(got[i].rcs_dbsm, kPoints[i].at("rcs")) << i;
  }
}

const std::vector<FieldSpec> kPacked = {{"x", 0, kFloat32},
                                        {"y", 4, kFloat32},
                                        {"z", 8, kFloat32},
                                        {"radial_speed", 12, kFloat32},
                                        {"rcs", 16, kFloat32}};

TEST(PointCloud2Parser, PackedFloat32Cloud) {
  expectSamePoints(parse(makeCloud(kPacked, 20, false, kPoints)));
}

TEST(PointCloud2Parser, OddFieldOrderAndPaddedPointStepGiveTheSamePoints) {
  const std::vector<FieldSpec> odd = {{"rcs", 0, kFloat32},
                                      {"radial_speed", 8, kFloat32},
                                      {"z", 12, kFloat32},
                                      {"y", 20, kFloat32},
                                      {"x", 28, kFloat32}};
  expectSamePoints(parse(makeCloud(odd, 48, false, kPoints)));
}

TEST(PointCloud2Parser, Float64AndBigEndianVariantsGiveTheSamePoints) {
  const std::vector<FieldSpec> f64 = {{"x", 0, kFloat64},
                                      {"y", 8, kFloat64},
                                      {"z", 16, kFloat64},
                                      {"radial_speed", 24, kFloat64},
                                      {"rcs", 32, kFloat64}};
  expectSamePoints(parse(makeCloud(f64, 40, false, kPoints)));
  expectSamePoints(parse(makeCloud(f64, 40, true, kPoints)));
  expectSamePoints(parse(makeCloud(kPacked, 20, true, kPoints)));
}

TEST(PointCloud2Parser, RowStepWithRowPaddingIsHonoured) {
  std::vector<std::map<std::string, double>> four = kPoints;
  four.push_back(kPoints[0]);
  const auto pts = parse(makeCloud(kPacked, 20, false, four, 2, 12));
  ASSERT_EQ(pts.size(), 4u);
  EXPECT_EQ(pts[2].x_m, 1.5);
  EXPECT_EQ(pts[3].range_rate_mps, -4.75);
}

TEST(PointCloud2Parser, IntegerDatatypesAreDecodedBigAndLittleEndian) {
  const std::vector<FieldSpec> ints = {{"x", 0, kInt32},    {"y", 4, kInt16},
                                       {"z", 6, kInt8},     {"radial_speed", 8, kFloat32},
                                       {"rcs", 12, kUint8}, {"noise", 13, kUint16},
                                       {"ts", 16, kUint32}};
  const std::vector<std::map<std::string, double>> pts_in = {{{"x", -70000},
                                                              {"y", -300},
                                                              {"z", -5},
                                                              {"radial_speed", 2.5},
                                                              {"rcs", 200},
                                                              {"noise", 60000},
                                                              {"ts", 4000000000.0}}};
  for (bool be : {false, true}) {
    const auto pts = parse(makeCloud(ints, 20, be, pts_in));
    ASSERT_EQ(pts.size(), 1u);
    EXPECT_EQ(pts[0].x_m, -70000.0);
    EXPECT_EQ(pts[0].y_m, -300.0);
    EXPECT_EQ(pts[0].z_m, -5.0);
    EXPECT_EQ(pts[0].range_rate_mps, 2.5);
    EXPECT_EQ(pts[0].rcs_dbsm, 200.0);
  }
}

TEST(PointCloud2Parser, EachDriverRangeRateNameIsRecognised) {
  for (const char* name : {"radial_speed", "doppler", "velocity", "v_r", "range_rate"}) {
    std::vector<FieldSpec> fields = kPacked;
    fields[3].name = name;
    std::vector<std::map<std::string, double>> pts_in = kPoints;
    for (auto& p : pts_in) p[name] = p.at("radial_speed");
    RadarPointsInfo info;
    expectSamePoints(parse(makeCloud(fields, 20, false, pts_in), &info));
    EXPECT_EQ(info.range_rate_field, name);
  }
}

TEST(PointCloud2Parser, PowerOrAmplitudeServeAsRcsAndNoRcsMeansEqualWeights) {
  for (const char* name : {"power", "amplitude"}) {
    std::vector<FieldSpec> fields = kPacked;
    fields[4].name = name;
    std::vector<std::map<std::string, double>> pts_in = kPoints;
    for (auto& p : pts_in) p[name] = p.at("rcs");
    RadarPointsInfo info;
    expectSamePoints(parse(makeCloud(fields, 20, false, pts_in), &info));
    EXPECT_EQ(info.rcs_field, name);
  }
  std::vector<FieldSpec> no_rcs(kPacked.begin(), kPacked.begin() + 4);
  RadarPointsInfo info;
  const auto pts = parse(makeCloud(no_rcs, 20, false, kPoints), &info);
  ASSERT_EQ(pts.size(), 3u);
  EXPECT_EQ(info.rcs_field, "");
  for (const auto& p : pts) EXPECT_EQ(p.rcs_dbsm, 0.0);
}

TEST(PointCloud2Parser, CloudWithoutRangeRateIsRefusedNamingItsFields) {
  const std::vector<FieldSpec> fields = {
      {"x", 0, kFloat32}, {"y", 4, kFloat32}, {"z", 8, kFloat32}, {"intensity", 12, kFloat32}};
  std::vector<std::map<std::string, double>> pts_in = kPoints;
  for (auto& p : pts_in) p["intensity"] = 1.0;
  std::vector<RadarPoint> pts;
  RadarPointsInfo info;
  const std::string problem =
      rdogm::convert::fromPointCloud2(makeCloud(fields, 16, false, pts_in), pts, info);
  EXPECT_EQ(problem,
            "PointCloud2 (frame 'radar_1') has no range-rate field (radial_speed, doppler, "
            "velocity, v_r, range_rate); fields: x, y, z, intensity");
  EXPECT_TRUE(pts.empty());
}

TEST(PointCloud2Parser, TruncatedDataIsRefused) {
  auto c = makeCloud(kPacked, 20, false, kPoints);
  auto data = c.data();
  data.resize(59);  // 3 points x 20 bytes need 60
  c.data(data);
  std::vector<RadarPoint> pts;
  RadarPointsInfo info;
  EXPECT_EQ(rdogm::convert::fromPointCloud2(c, pts, info),
            "PointCloud2 data has 59 bytes, 1 x 3 points of 20 bytes need 60");
  EXPECT_TRUE(pts.empty());
}

TEST(PointCloud2Parser, FieldOutsidePointStepIsRefused) {
  auto c = makeCloud(kPacked, 20, false, kPoints);
  c.point_step(18);  // rcs at 16..20 no longer fits
  std::vector<RadarPoint> pts;
  RadarPointsInfo info;
  EXPECT_EQ(rdogm::convert::fromPointCloud2(c, pts, info),
            "PointCloud2 field 'rcs' (offset 16, 4 bytes) lies outside point_step 18");
}

TEST(PointCloud2Parser, NonFinitePointsAreSkippedAndCounted) {
  auto pts_in = kPoints;
  pts_in[1]["radial_speed"] = std::nan("");
  RadarPointsInfo info;
  const auto pts = parse(makeCloud(kPacked, 20, false, pts_in), &info);
  EXPECT_EQ(pts.size(), 2u);
  EXPECT_EQ(info.nonfinite, 1u);
}

std::vector<std::uint8_t> serializeCloud(sensor_msgs::msg::PointCloud2& c) {
  sensor_msgs::msg::PointCloud2PubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&c)());
  EXPECT_TRUE(type.serialize(&c, &payload));
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

// tests/fuzz fuzz_ros2_input, crash-c07955db: a PointCloud2 sample whose is_bigendian byte is
// neither 0 nor 1. Fast CDR throws BadParamException, which the generated
// PointCloud2PubSubType::deserialize did not catch, so it escaped from the DataReader's take in
// dogm_bridge --ros2-input. Now the type support refuses the bytes and leaves a default message,
// which the parser refuses (no x/y fields).
TEST(PointCloud2Parser, MalformedCdrSampleIsRefusedByTheTypeSupportAndThenByTheParser) {
  auto c = makeCloud(kPacked, 20, false, kPoints);
  const auto little = serializeCloud(c);
  c.is_bigendian(true);
  auto bytes = serializeCloud(c);
  ASSERT_EQ(bytes.size(), little.size());
  std::size_t flag = 0;  // the one byte that differs is is_bigendian
  while (flag < bytes.size() && bytes[flag] == little[flag]) ++flag;
  ASSERT_LT(flag, bytes.size());
  bytes[flag] = 2;

  eprosima::fastrtps::rtps::SerializedPayload_t payload(static_cast<std::uint32_t>(bytes.size()));
  std::memcpy(payload.data, bytes.data(), bytes.size());
  payload.length = static_cast<std::uint32_t>(bytes.size());
  sensor_msgs::msg::PointCloud2PubSubType type;
  sensor_msgs::msg::PointCloud2 back;
  bool accepted = true;
  EXPECT_NO_THROW(accepted = type.deserialize(&payload, &back));
  EXPECT_FALSE(accepted);
  EXPECT_TRUE(back.fields().empty());  // reset to a default message, nothing half-read
  EXPECT_TRUE(back.data().empty());
  std::vector<RadarPoint> pts;
  RadarPointsInfo info;
  EXPECT_NE(rdogm::convert::fromPointCloud2(back, pts, info).find("has no x/y fields"),
            std::string::npos);
  EXPECT_TRUE(pts.empty());
}

rdogm::bridge::Ros2Sensor radar1() {
  return rdogm::bridge::Ros2InputConfig::defaults().sensors.at("radar_1");
}

TEST(RadarReturns, RangeAzimuthBecomeVehicleXYThroughTheMounting) {
  radar_msgs::msg::RadarScan s;
  s.header().frame_id("radar_1");
  radar_msgs::msg::RadarReturn r;
  r.range(10.0f);
  r.azimuth(0.25f);
  r.elevation(0.0f);
  r.doppler_velocity(-2.0f);
  r.amplitude(5.0f);
  radar_msgs::msg::RadarReturn up = r;
  up.elevation(0.5f);
  s.returns({r, up});
  std::vector<RadarPoint> pts;
  RadarPointsInfo info;
  ASSERT_EQ(rdogm::convert::fromRadarReturns(s, pts, info), "");
  ASSERT_EQ(pts.size(), 2u);
  rdogm::RadarScanData scan;
  rdogm::EgoState ego;  // standing still: compensated = raw
  rdogm::bridge::assembleScan(radar1(), false, pts, 1000, ego, scan);
  ASSERT_EQ(scan.detections.size(), 2u);
  const auto& d = scan.detections[0];
  // x_cc = mx + r·cos(az + yaw), y_cc = my + r·sin(az + yaw) with radar_1 (3.663, -0.873, -1.484)
  EXPECT_NEAR(d.x_m, 3.663 + 10.0 * std::cos(0.25 - 1.48418552), 1e-5);
  EXPECT_NEAR(d.y_m, -0.873 + 10.0 * std::sin(0.25 - 1.48418552), 1e-5);
  EXPECT_NEAR(d.range_m, 10.0, 1e-5);
  EXPECT_NEAR(d.azimuth_rad, 0.25, 1e-6);
  EXPECT_NEAR(d.range_rate_mps, -2.0, 1e-6);
  EXPECT_NEAR(d.range_rate_compensated_mps, -2.0, 1e-6);
  EXPECT_EQ(d.rcs_dbsm, 5.0);
  // Elevated return: the ground-plane range is r·cos(el), the range rate r'/cos(el).
  const auto& e = scan.detections[1];
  EXPECT_NEAR(e.range_m, 10.0 * std::cos(0.5), 1e-5);
  EXPECT_NEAR(e.azimuth_rad, 0.25, 1e-6);
  EXPECT_NEAR(e.range_rate_mps, -2.0 / std::cos(0.5), 1e-5);
  EXPECT_EQ(scan.sensor.id, 1);
  EXPECT_EQ(scan.timestamp_us, 1000);
}

TEST(ScanAssembly, RawRangeRateIsEgoCompensatedAndCompensatedInputIsUncompensated) {
  // A front radar on the centre line; the ego drives at 10 m/s: a static point straight ahead
  // closes at -10 m/s raw, 0 compensated; one at 90° azimuth has no radial ego component.
  rdogm::bridge::Ros2Sensor front;
  front.mount.id = 1;
  front.mount.x_m = 3.9;
  rdogm::EgoState ego;
  ego.vx_mps = 10.0;
  const std::vector<RadarPoint> raw = {{20.0, 0.0, 0.0, -10.0, 0.0}, {0.0, 5.0, 0.0, 0.0, 0.0}};
  rdogm::RadarScanData scan;
  rdogm::bridge::assembleScan(front, false, raw, 0, ego, scan);
  EXPECT_NEAR(scan.detections[0].range_rate_compensated_mps, 0.0, 1e-9);
  EXPECT_NEAR(scan.detections[1].range_rate_compensated_mps, 0.0, 1e-9);
  EXPECT_NEAR(scan.detections[0].x_m, 23.9, 1e-9);
  // With a yaw rate of 0.5 rad/s the point at 90° (vehicle (3.9, 5)) sees ω·mx = 1.95 m/s.
  ego.yaw_rate_rps = 0.5;
  rdogm::bridge::assembleScan(front, false, raw, 0, ego, scan);
  EXPECT_NEAR(scan.detections[1].range_rate_compensated_mps, 0.5 * 3.9, 1e-9);
  // Driver already compensates: the raw one is recovered.
  front.range_rate = rdogm::bridge::RangeRateKind::kCompensated;
  ego.yaw_rate_rps = 0.0;
  const std::vector<RadarPoint> comp = {{20.0, 0.0, 0.0, 0.0, 0.0}};
  rdogm::bridge::assembleScan(front, false, comp, 0, ego, scan);
  EXPECT_NEAR(scan.detections[0].range_rate_mps, -10.0, 1e-9);
  EXPECT_NEAR(scan.detections[0].range_rate_compensated_mps, 0.0, 1e-9);
}

TEST(ScanAssembly, BaseLinkCloudKeepsItsPositionsAndMeasuresFromTheBaseLinkMount) {
  const auto cfg = rdogm::bridge::Ros2InputConfig::defaults();
  const std::vector<RadarPoint> pts = {{10.0, 5.0, 0.0, -1.0, 3.0}};
  rdogm::RadarScanData scan;
  rdogm::bridge::assembleScan(*cfg.find("base_link"), true, pts, 0, rdogm::EgoState{}, scan);
  EXPECT_DOUBLE_EQ(scan.detections[0].x_m, 10.0);
  EXPECT_DOUBLE_EQ(scan.detections[0].y_m, 5.0);
  EXPECT_NEAR(scan.detections[0].range_m, std::hypot(10.0, 5.0), 1e-12);
  EXPECT_NEAR(scan.detections[0].azimuth_rad, std::atan2(5.0, 10.0), 1e-12);
  EXPECT_EQ(scan.sensor.id, 0);
  EXPECT_NEAR(scan.sensor.fov_half_rad, M_PI, 1e-12);
}

nav_msgs::msg::Odometry odomMsg(double t_s, double x, double yaw, double vx, double w) {
  nav_msgs::msg::Odometry o;
  o.header().stamp() =
      rdogm::convert::toRosTime(static_cast<std::int64_t>(std::llround(t_s * 1e6)));
  o.header().frame_id("odom");
  o.child_frame_id("base_link");
  o.pose().pose().position().x(x);
  o.pose().pose().orientation().z(std::sin(yaw / 2));
  o.pose().pose().orientation().w(std::cos(yaw / 2));
  o.twist().twist().linear().x(vx);
  o.twist().twist().angular().z(w);
  return o;
}

rdogm::OdometrySample sample(double t_s, double x, double yaw, double vx, double w) {
  rdogm::OdometrySample s;
  EXPECT_EQ(rdogm::convert::fromOdometry(odomMsg(t_s, x, yaw, vx, w), s), "");
  return s;
}

TEST(OdometryConversion, YawFromQuaternionAndTwistInBaseLink) {
  const auto s = sample(1.5, 7.0, 0.7, 12.0, -0.25);
  EXPECT_EQ(s.timestamp_us, 1500000);
  EXPECT_DOUBLE_EQ(s.x_m, 7.0);
  EXPECT_NEAR(s.yaw_rad, 0.7, 1e-12);
  EXPECT_DOUBLE_EQ(s.vx_mps, 12.0);
  EXPECT_DOUBLE_EQ(s.yaw_rate_rps, -0.25);
  auto bad = odomMsg(1.0, 0, 0, 0, 0);
  bad.pose().pose().orientation().w(0.0);
  rdogm::OdometrySample out;
  EXPECT_EQ(rdogm::convert::fromOdometry(bad, out), "Odometry orientation is a zero quaternion");
  bad = odomMsg(1.0, std::nan(""), 0, 0, 0);
  EXPECT_EQ(rdogm::convert::fromOdometry(bad, out), "Odometry has non-finite pose or twist values");
}

TEST(OdometryBuffer, InterpolatesLinearlyWithYawAlongTheShorterArc) {
  rdogm::bridge::OdometryBuffer buf(5.0);
  ASSERT_TRUE(buf.push(sample(0.0, 0.0, 3.1, 10.0, 0.0)));
  ASSERT_TRUE(buf.push(sample(0.1, 1.0, -3.1, 12.0, 0.2)));
  EXPECT_FALSE(buf.push(sample(0.1, 5.0, 0.0, 0.0, 0.0))) << "not later: refused";
  const auto e = buf.at(25000);
  EXPECT_NEAR(e.x_m, 0.25, 1e-9);
  EXPECT_NEAR(e.vx_mps, 10.5, 1e-9);
  EXPECT_NEAR(e.yaw_rate_rps, 0.05, 1e-9);
  // 3.1 → −3.1 crosses ±π: a quarter of the 0.083 rad step, not of −6.2 rad.
  EXPECT_NEAR(e.yaw_rad, 3.1 + 0.25 * (2 * M_PI - 6.2), 1e-9);
  // After the newest sample: moved on at constant speed and yaw rate.
  rdogm::bridge::OdometryBuffer straight(5.0);
  straight.push(sample(0.0, 0.0, 0.0, 10.0, 0.0));
  straight.push(sample(1.0, 10.0, 0.0, 10.0, 0.0));
  EXPECT_NEAR(straight.at(1200000).x_m, 12.0, 1e-9);
  EXPECT_NEAR(straight.at(-5).x_m, 0.0, 1e-12) << "before the first sample: the first";
}

TEST(Ros2Input, ScansWaitForOdometryAndTooOldOnesAreDroppedAndCounted) {
  rdogm::bridge::Ros2InputConfig cfg = rdogm::bridge::Ros2InputConfig::defaults();
  cfg.max_scan_age_s = 0.5;
  cfg.odometry_wait_s = 0.3;
  cfg.max_extrapolation_s = 0.05;
  rdogm::bridge::Ros2Input in(cfg);
  auto pending = [](double t_s, const std::string& frame, double received_s) {
    rdogm::bridge::PendingScan p;
    p.timestamp_us = static_cast<std::int64_t>(std::llround(t_s * 1e6));
    p.frame_id = frame;
    p.points = {{10.0, 0.0, 0.0, -1.0, 0.0}};
    p.received_s = received_s;
    return p;
  };
  for (int i = 0; i <= 10; ++i) in.addOdometry(sample(0.1 * i, 1.0 * i, 0.0, 10.0, 0.0));
  std::vector<rdogm::RadarScanData> out;
  in.addRadar(pending(0.45, "radar_1", 100.0), true, "", 0);  // 0.55 s older than 1.0: dropped
  in.addRadar(pending(0.55, "radar_2", 100.0), true, "", 0);  // 0.45 s: interpolated
  in.addRadar(pending(0.5, "radar_9", 100.0), true, "", 0);   // unknown frame
  in.addRadar(pending(0.6, "radar_1", 100.0), true, "no range-rate field", 0);  // refused
  in.addRadar(pending(1.05, "/radar_3", 100.0), false, "", 0);  // newer than odometry: waits
  in.poll(100.1, out);
  ASSERT_EQ(out.size(), 1u);
  EXPECT_EQ(out[0].sensor.id, 2);
  EXPECT_NEAR(out[0].ego.x_m, 5.5, 1e-9);
  in.addOdometry(sample(1.1, 11.0, 0.0, 10.0, 0.0));
  in.poll(100.15, out);
  ASSERT_EQ(out.size(), 2u);
  EXPECT_EQ(out[1].sensor.id, 3);
  EXPECT_NEAR(out[1].ego.x_m, 10.5, 1e-9);
  // No odometry after the wait: within 0.05 s extrapolated, beyond dropped.
  in.addRadar(pending(1.14, "radar_4", 200.0), true, "", 0);
  in.addRadar(pending(1.2, "radar_4", 200.0), true, "", 0);
  in.poll(200.1, out);
  EXPECT_EQ(out.size(), 2u) << "still waiting";
  in.poll(200.4, out);
  ASSERT_EQ(out.size(), 3u);
  EXPECT_NEAR(out[2].ego.x_m, 11.4, 1e-9);
  const auto c = in.takePeriod();
  EXPECT_EQ(c.clouds, 6u);
  EXPECT_EQ(c.returns, 1u);
  EXPECT_EQ(c.odometry, 12u);
  EXPECT_EQ(c.published, 3u);
  EXPECT_EQ(c.too_old, 1u);
  EXPECT_EQ(c.unknown_frame, 1u);
  EXPECT_EQ(c.refused, 1u);
  EXPECT_EQ(c.extrapolated, 1u);
  EXPECT_EQ(c.no_odometry, 1u);
}

TEST(Ros2InputConfig, ProjectSensorsYamlHasTheRadarScenesMountings) {
  const auto cfg =
      rdogm::bridge::Ros2InputConfig::fromYamlFile(std::string(RDOGM_CONFIG_DIR) + "/sensors.yaml");
  ASSERT_EQ(cfg.sensors.size(), 4u);
  const auto& r1 = cfg.sensors.at("radar_1");
  EXPECT_EQ(r1.mount.id, 1);
  EXPECT_DOUBLE_EQ(r1.mount.x_m, 3.663);
  EXPECT_DOUBLE_EQ(r1.mount.yaw_rad, -1.48418552);
  EXPECT_NEAR(r1.mount.fov_half_rad, 70.0 * M_PI / 180.0, 1e-12);
  EXPECT_EQ(r1.range_rate, rdogm::bridge::RangeRateKind::kRaw);
  EXPECT_DOUBLE_EQ(cfg.max_scan_age_s, 0.5);
  EXPECT_NE(cfg.find("base_link"), nullptr);
  EXPECT_EQ(cfg.find("radar_7"), nullptr);
}

TEST(Ros2InputConfig, PerSensorRangeRateKindAndErrorsNameTheFile) {
  const std::string path = std::string(::testing::TempDir()) + "ros2_sensors_test.yaml";
  {
    std::ofstream f(path);
    f << "range_rate: compensated\nsensors:\n  radar_7: {id: 7, x_m: 1.0, y_m: 0.0, yaw_deg: 90,"
         " fov_half_deg: 60, max_range_m: 50, range_rate: raw}\n  radar_8: {id: 8}\n";
  }
  const auto cfg = rdogm::bridge::Ros2InputConfig::fromYamlFile(path);
  ASSERT_EQ(cfg.sensors.size(), 2u);
  EXPECT_EQ(cfg.sensors.at("radar_7").range_rate, rdogm::bridge::RangeRateKind::kRaw);
  EXPECT_NEAR(cfg.sensors.at("radar_7").mount.yaw_rad, M_PI / 2, 1e-12);
  EXPECT_EQ(cfg.sensors.at("radar_8").range_rate, rdogm::bridge::RangeRateKind::kCompensated);
  {
    std::ofstream f(path);
    f << "range_rate: sometimes\n";
  }
  try {
    rdogm::bridge::Ros2InputConfig::fromYamlFile(path);
    FAIL() << "accepted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find(path), std::string::npos) << e.what();
    EXPECT_NE(std::string(e.what()).find("range_rate"), std::string::npos) << e.what();
  }
}

}  // namespace
