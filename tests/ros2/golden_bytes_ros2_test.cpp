// Golden CDR bytes of the ROS 2 types the ROS 2 interop publishes or reads (beyond Header and
// OccupancyGrid, pinned in tests/dds/golden_bytes_test.cpp): written by hand from the CDR rules
// (XCDR1, little endian, encapsulation 00 01 00 00, alignment relative to the body, strings
// counted with their NUL), so a field order or type slip in the IDL shows up without ROS.
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "octomap_msgs/msg/OctomapPubSubTypes.h"
#include "radar_msgs/msg/RadarScanPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"
#include "visualization_msgs/msg/MarkerPubSubTypes.h"

namespace {

template <class PubSubType>
std::vector<std::uint8_t> serialize(typename PubSubType::type& msg) {
  PubSubType type;
  const std::uint32_t max_size = type.getSerializedSizeProvider(&msg)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(max_size);
  EXPECT_TRUE(type.serialize(&msg, &payload));
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

/// Where two byte strings first differ (body offset), for the failure message.
std::string firstDifference(const std::vector<std::uint8_t>& a,
                            const std::vector<std::uint8_t>& b) {
  std::size_t i = 0;
  while (i < a.size() && i < b.size() && a[i] == b[i]) ++i;
  if (i == a.size() && i == b.size()) return "equal";
  return "sizes " + std::to_string(a.size()) + " vs " + std::to_string(b.size()) +
         ", first difference at body offset " + std::to_string(static_cast<long>(i) - 4);
}

/// Builds the expected bytes; offsets in comments are relative to the body (after the 4-byte
/// encapsulation header), which is what CDR alignment refers to.
struct Bytes {
  std::vector<std::uint8_t> v{0x00, 0x01, 0x00, 0x00};
  std::size_t body() const { return v.size() - 4; }
  void u8(std::uint8_t x) { v.push_back(x); }
  void u32(std::uint32_t x) {
    for (int i = 0; i < 4; ++i) v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
  }
  void f32(float f) {
    std::uint32_t x;
    std::memcpy(&x, &f, 4);
    u32(x);
  }
  void f64(double d) {
    std::uint64_t x;
    std::memcpy(&x, &d, 8);
    for (int i = 0; i < 8; ++i) v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
  }
  void pad(std::size_t n) { v.insert(v.end(), n, 0x00); }
  void str(const std::string& s) {  // length includes the NUL
    u32(static_cast<std::uint32_t>(s.size() + 1));
    v.insert(v.end(), s.begin(), s.end());
    v.push_back(0x00);
  }
  void header(const std::string& frame) {  // stamp {1, 2}
    u32(1);
    u32(2);
    str(frame);
  }
};

TEST(GoldenBytesRos2, OnePointPointCloud2) {
  sensor_msgs::msg::PointCloud2 c;
  c.header().stamp().sec(1);
  c.header().stamp().nanosec(2);
  c.header().frame_id("map");
  c.height(1);
  c.width(1);
  sensor_msgs::msg::PointField f;
  f.name("x");
  f.offset(0);
  f.datatype(7);
  f.count(1);
  c.fields({f});
  c.is_bigendian(false);
  c.point_step(4);
  c.row_step(4);
  c.data({0x00, 0x00, 0x80, 0x3f});  // 1.0f
  c.is_dense(true);

  Bytes e;
  e.header("map");                                  // 0..16
  e.u32(1);                                         // 16: height
  e.u32(1);                                         // 20: width
  e.u32(1);                                         // 24: fields length
  e.str("x");                                       // 28: name length 2, 'x', NUL -> 34
  e.pad(2);                                         // 34: align 4
  e.u32(0);                                         // 36: offset
  e.u8(7);                                          // 40: datatype FLOAT32
  e.pad(3);                                         // 41: align 4
  e.u32(1);                                         // 44: count
  e.u8(0);                                          // 48: is_bigendian
  e.pad(3);                                         // 49
  e.u32(4);                                         // 52: point_step
  e.u32(4);                                         // 56: row_step
  e.u32(4);                                         // 60: data length
  e.v.insert(e.v.end(), {0x00, 0x00, 0x80, 0x3f});  // 64: data
  e.u8(1);                                          // 68: is_dense
  ASSERT_EQ(e.body(), 69u);
  const auto got = serialize<sensor_msgs::msg::PointCloud2PubSubType>(c);
  EXPECT_EQ(got, e.v) << firstDifference(got, e.v);
}

TEST(GoldenBytesRos2, OdometryAlignsPoseDoublesToEightBytes) {
  nav_msgs::msg::Odometry o;
  o.header().stamp().sec(1);
  o.header().stamp().nanosec(2);
  o.header().frame_id("odom");
  o.child_frame_id("base_link");
  o.pose().pose().position().x(1.0);
  o.pose().pose().position().y(2.0);
  o.pose().pose().position().z(3.0);
  o.pose().pose().orientation().w(1.0);
  o.pose().covariance()[0] = 0.5;
  o.twist().twist().linear().x(4.0);
  o.twist().twist().angular().z(0.25);
  o.twist().covariance()[35] = 0.125;

  Bytes e;
  e.header("odom");    // 0: sec, 4: nanosec, 8: length 5, 12: "odom\0" -> 17
  e.pad(3);            // 17: align 4
  e.str("base_link");  // 20: length 10, 24: chars -> 34
  e.pad(6);            // 34: the doubles start at 40
  e.f64(1.0);          // 40: position
  e.f64(2.0);
  e.f64(3.0);
  e.f64(0.0);  // 64: orientation x y z w
  e.f64(0.0);
  e.f64(0.0);
  e.f64(1.0);
  e.f64(0.5);  // 96: pose covariance[0]
  for (int i = 1; i < 36; ++i) e.f64(0.0);
  ASSERT_EQ(e.body(), 384u);
  e.f64(4.0);  // 384: twist.linear
  e.f64(0.0);
  e.f64(0.0);
  e.f64(0.0);  // 408: twist.angular
  e.f64(0.0);
  e.f64(0.25);
  for (int i = 0; i < 35; ++i) e.f64(0.0);  // 432: twist covariance
  e.f64(0.125);                             // covariance[35]
  ASSERT_EQ(e.body(), 720u);
  const auto got = serialize<nav_msgs::msg::OdometryPubSubType>(o);
  EXPECT_EQ(got, e.v) << firstDifference(got, e.v);
}

TEST(GoldenBytesRos2, SmallBinaryOctomap) {
  octomap_msgs::msg::Octomap m;
  m.header().stamp().sec(1);
  m.header().stamp().nanosec(2);
  m.header().frame_id("map");
  m.binary(true);
  m.id("OcTree");
  m.resolution(0.25);
  m.data({1, -2, 3});

  Bytes e;
  e.header("map");                            // 0..16
  e.u8(1);                                    // 16: binary
  e.pad(3);                                   // 17
  e.str("OcTree");                            // 20: length 7, 24: chars -> 31
  e.pad(1);                                   // 31: resolution at 32
  e.f64(0.25);                                // 32
  e.u32(3);                                   // 40: data length
  e.v.insert(e.v.end(), {0x01, 0xfe, 0x03});  // 44: int8 data
  ASSERT_EQ(e.body(), 47u);
  const auto got = serialize<octomap_msgs::msg::OctomapPubSubType>(m);
  EXPECT_EQ(got, e.v) << firstDifference(got, e.v);
}

void fillCube(visualization_msgs::msg::Marker& k) {
  k.header().stamp().sec(1);
  k.header().stamp().nanosec(2);
  k.header().frame_id("map");
  k.ns("a");
  k.id(7);
  k.type(1);    // CUBE
  k.action(0);  // ADD
  k.pose().position().x(1.0);
  k.pose().position().y(2.0);
  k.pose().orientation().w(1.0);
  k.scale().x(4.0);
  k.scale().y(2.0);
  k.scale().z(1.5);
  k.color().r(1.0f);
  k.color().a(0.5f);
  k.lifetime().sec(0);
  k.lifetime().nanosec(500000000);
  k.frame_locked(false);
  k.text("t");
  k.mesh_use_embedded_materials(true);
}

void expectCube(Bytes& e) {
  e.header("map");  // 0..16
  e.str("a");       // 16: length 2, 20: "a\0" -> 22
  e.pad(2);
  e.u32(7);    // 24: id
  e.u32(1);    // 28: type
  e.u32(0);    // 32: action
  e.pad(4);    // 36: the pose doubles start at 40
  e.f64(1.0);  // 40: pose.position
  e.f64(2.0);
  e.f64(0.0);
  e.f64(0.0);  // 64: pose.orientation
  e.f64(0.0);
  e.f64(0.0);
  e.f64(1.0);
  e.f64(4.0);  // 96: scale
  e.f64(2.0);
  e.f64(1.5);
  e.f32(1.0f);  // 120: color r g b a
  e.f32(0.0f);
  e.f32(0.0f);
  e.f32(0.5f);
  e.u32(0);          // 136: lifetime.sec
  e.u32(500000000);  // 140: lifetime.nanosec
  e.u8(0);           // 144: frame_locked
  e.pad(3);
  e.u32(0);   // 148: points (empty)
  e.u32(0);   // 152: colors (empty)
  e.str("");  // 156: texture_resource: length 1, NUL -> 161
  e.pad(3);
  e.u32(0);  // 164: texture.header.stamp (0, 0)
  e.u32(0);
  e.str("");  // 172: texture.header.frame_id "" -> 177
  e.pad(3);
  e.str("");  // 180: texture.format -> 185
  e.pad(3);
  e.u32(0);    // 188: texture.data (empty)
  e.u32(0);    // 192: uv_coordinates (empty)
  e.str("t");  // 196: text -> 202
  e.pad(2);
  e.str("");  // 204: mesh_resource -> 209
  e.pad(3);
  e.str("");  // 212: mesh_file.filename -> 217
  e.pad(3);
  e.u32(0);  // 220: mesh_file.data (empty)
  e.u8(1);   // 224: mesh_use_embedded_materials
}

TEST(GoldenBytesRos2, OneCubeMarkerWithHumbleLayout) {
  visualization_msgs::msg::Marker k;
  fillCube(k);
  Bytes e;
  expectCube(e);
  ASSERT_EQ(e.body(), 225u);
  const auto got = serialize<visualization_msgs::msg::MarkerPubSubType>(k);
  EXPECT_EQ(got, e.v) << firstDifference(got, e.v);
}

TEST(GoldenBytesRos2, MarkerArrayOfOneCubeRealignsThePoseDoubles) {
  visualization_msgs::msg::MarkerArray a;
  a.markers().resize(1);
  fillCube(a.markers()[0]);
  Bytes e;
  e.u32(1);  // 0: markers length; the Marker starts at body offset 4
  // The marker starts at body offset 4: header 4..20, ns 20..26, id 28, type 32, action 36, so
  // pose lands on 40 without padding, and from there on every offset equals the lone Marker's.
  e.header("map");
  e.str("a");
  e.pad(2);
  e.u32(7);
  e.u32(1);
  e.u32(0);  // ends at 40
  Bytes cube;
  expectCube(cube);  // reference layout at offset 0: the bytes from pose on are the same
  const std::size_t pose_at = 4 + 40;  // body offset of pose in `cube` (+4: its encapsulation)
  e.v.insert(e.v.end(), cube.v.begin() + static_cast<long>(pose_at), cube.v.end());
  ASSERT_EQ(e.body(), 225u);
  const auto got = serialize<visualization_msgs::msg::MarkerArrayPubSubType>(a);
  EXPECT_EQ(got, e.v) << firstDifference(got, e.v);
}

TEST(GoldenBytesRos2, RadarMsgsRadarScanOfOneReturn) {
  radar_msgs::msg::RadarScan s;
  s.header().stamp().sec(1);
  s.header().stamp().nanosec(2);
  s.header().frame_id("map");
  radar_msgs::msg::RadarReturn r;
  r.range(10.0f);
  r.azimuth(0.5f);
  r.elevation(-0.25f);
  r.doppler_velocity(-3.0f);
  r.amplitude(12.0f);
  s.returns({r});
  Bytes e;
  e.header("map");  // 0..16
  e.u32(1);         // 16: returns length
  e.f32(10.0f);     // 20: range, azimuth, elevation, doppler_velocity, amplitude
  e.f32(0.5f);
  e.f32(-0.25f);
  e.f32(-3.0f);
  e.f32(12.0f);
  ASSERT_EQ(e.body(), 40u);
  const auto got = serialize<radar_msgs::msg::RadarScanPubSubType>(s);
  EXPECT_EQ(got, e.v) << firstDifference(got, e.v);
}

}  // namespace
