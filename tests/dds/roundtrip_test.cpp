// Loopback round trip of every message type the project puts on a topic, field by field, over UDP
// restricted to 127.0.0.1 (intra-process delivery off, so the bytes really cross the transport).
#include <gtest/gtest.h>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "dds_test_util.hpp"
#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "nav_msgs/msg/OdometryPubSubTypes.h"
#include "octomap_msgs/msg/OctomapPubSubTypes.h"
#include "radar_msgs/msg/RadarScanPubSubTypes.h"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm_msgs/msg/DynamicGridPubSubTypes.h"
#include "rdogm_msgs/msg/DynamicObjectArrayPubSubTypes.h"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"
#include "sensor_msgs/msg/PointCloud2PubSubTypes.h"
#include "visualization_msgs/msg/MarkerArrayPubSubTypes.h"

namespace {



class RoundTrip : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    eprosima::fastrtps::LibrarySettingsAttributes lib;
    lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
    eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);
  }
  void SetUp() override {
    rdogm::dds::ParticipantOptions o;
    o.domain_id = rdogm::test::testDomain();
    o.profiles_file = rdogm::test::profile("loopback_udp.xml");
    o.name = "roundtrip_writer";
    writer_participant_ = std::make_unique<rdogm::dds::Participant>(o);
    o.name = "roundtrip_reader";
    reader_participant_ = std::make_unique<rdogm::dds::Participant>(o);
  }
  void TearDown() override {
    reader_participant_.reset();
    writer_participant_.reset();
  }

  /// Writes `msg` on a fresh topic and returns what a second participant received.
  template <class PubSubType>
  typename PubSubType::type roundTrip(const typename PubSubType::type& msg,
                                      const std::string& topic) {
    rdogm::dds::Reader<PubSubType> reader(*reader_participant_, topic, rdogm::dds::TopicQos::reliableVolatile(10));
    rdogm::dds::Writer<PubSubType> writer(*writer_participant_, topic, rdogm::dds::TopicQos::reliableVolatile(10));
    EXPECT_TRUE(writer.waitForMatch(1, rdogm::test::kMatchTimeout)) << topic;
    EXPECT_TRUE(reader.waitForMatch(1, rdogm::test::kMatchTimeout)) << topic;
    EXPECT_TRUE(writer.write(msg));
    typename PubSubType::type got;
    EXPECT_TRUE(reader.takeWait(got, std::chrono::seconds(10))) << topic;
    return got;
  }

  std::unique_ptr<rdogm::dds::Participant> writer_participant_;
  std::unique_ptr<rdogm::dds::Participant> reader_participant_;
};

void fillHeader(std_msgs::msg::Header& h, const std::string& frame) {
  h.stamp().sec(1700000000);
  h.stamp().nanosec(123456789);
  h.frame_id(frame);
}

void fillPose(geometry_msgs::msg::Pose& p, double k) {
  p.position().x(1.5 * k);
  p.position().y(-2.25 * k);
  p.position().z(0.125 * k);
  p.orientation().x(0.1);
  p.orientation().y(0.2);
  p.orientation().z(0.3);
  p.orientation().w(0.9);
}

TEST_F(RoundTrip, RdogmRadarScanEveryField) {
  rdogm_msgs::msg::RadarScan m;
  fillHeader(m.header(), "radar_3");
  m.sensor_id(3);
  m.mount_x(3.86);
  m.mount_y(0.70);
  m.mount_yaw(0.436);
  m.fov_half_angle(1.2217f);
  m.min_range(0.5f);
  m.max_range(100.0f);
  m.azimuth_std(0.0175f);
  m.range_std(0.15f);
  m.range_rate_std(0.1f);
  m.ego_x(-172.25);
  m.ego_y(-226.5);
  m.ego_yaw(2.1);
  m.ego_vx(8.5);
  m.ego_yaw_rate(-0.05);
  for (int i = 0; i < 700; ++i) {
    rdogm_msgs::msg::RadarDetection d;
    d.x(1.0f + i);
    d.y(-0.5f * i);
    d.range(2.5f + i);
    d.azimuth(-1.0f + 0.002f * i);
    d.range_rate(-8.0f + 0.01f * i);
    d.range_rate_compensated(0.04f * i);
    d.rcs(-28.3f + 0.1f * i);
    m.detections().push_back(d);
  }
  const auto got = roundTrip<rdogm_msgs::msg::RadarScanPubSubType>(m, "rt/test/radar_scan");
  EXPECT_EQ(got, m);
  ASSERT_EQ(got.detections().size(), 700u);
  EXPECT_FLOAT_EQ(got.detections()[699].rcs(), -28.3f + 0.1f * 699);
  EXPECT_DOUBLE_EQ(got.ego_x(), -172.25);
  EXPECT_EQ(got.header().frame_id(), "radar_3");
}

TEST_F(RoundTrip, RdogmDynamicGridEveryField) {
  rdogm_msgs::msg::DynamicGrid m;
  fillHeader(m.header(), "odom");
  m.sensor_id(1);
  m.resolution(0.2f);
  m.width(50);
  m.height(40);
  fillPose(m.origin(), 1.0);
  fillPose(m.ego_pose(), 2.0);
  m.ego_twist().linear().x(8.0);
  m.ego_twist().angular().z(0.1);
  const std::size_t n = 50 * 40;
  for (std::size_t i = 0; i < n; ++i) {
    m.p_unknown().push_back(static_cast<std::uint8_t>(i % 256));
    m.p_free().push_back(static_cast<std::uint8_t>((i * 7) % 256));
    m.p_static().push_back(static_cast<std::uint8_t>((i * 13) % 256));
    m.p_dynamic().push_back(static_cast<std::uint8_t>((i * 17) % 256));
  }
  for (std::uint32_t k = 0; k < 30; ++k) {
    m.vel_cells().push_back(k * 11);
    m.mean_vx().push_back(0.5f * k);
    m.mean_vy().push_back(-0.25f * k);
    m.var_vx().push_back(0.01f * k);
    m.var_vy().push_back(0.02f * k);
    m.cov_vxy().push_back(-0.005f * k);
  }
  m.num_particles(12345);
  const auto got = roundTrip<rdogm_msgs::msg::DynamicGridPubSubType>(m, "rt/test/grid");
  EXPECT_EQ(got, m);
  EXPECT_EQ(got.p_dynamic()[1999], m.p_dynamic()[1999]);
  EXPECT_EQ(got.vel_cells()[29], 29u * 11u);
  EXPECT_EQ(got.num_particles(), 12345u);
}

TEST_F(RoundTrip, RdogmDynamicObjectArrayEveryField) {
  rdogm_msgs::msg::DynamicObjectArray m;
  fillHeader(m.header(), "odom");
  for (std::uint32_t k = 0; k < 5; ++k) {
    rdogm_msgs::msg::DynamicObject o;
    o.id(100 + k);
    o.class_id(static_cast<std::uint8_t>(k));
    o.class_name(k == 0 ? "car" : "pedestrian");
    o.score(0.1f * k);
    o.x(-170.5 + k);
    o.y(-220.25 - k);
    o.vx(8.3f);
    o.vy(-0.2f);
    o.length(4.5f);
    o.width(1.8f);
    o.yaw(0.3f);
    o.age(2.5f);
    o.num_particles(80 + k);
    m.objects().push_back(o);
  }
  const auto got = roundTrip<rdogm_msgs::msg::DynamicObjectArrayPubSubType>(m, "rt/test/objects");
  EXPECT_EQ(got, m);
  ASSERT_EQ(got.objects().size(), 5u);
  EXPECT_EQ(got.objects()[4].id(), 104u);
}

TEST_F(RoundTrip, NavMsgsOccupancyGridAndOdometry) {
  nav_msgs::msg::OccupancyGrid g;
  fillHeader(g.header(), "odom");
  g.info().resolution(0.2f);
  g.info().width(3);
  g.info().height(2);
  fillPose(g.info().origin(), 1.0);
  g.data({-1, 0, 50, 100, -1, 7});
  EXPECT_EQ(roundTrip<nav_msgs::msg::OccupancyGridPubSubType>(g, "rt/test/occupancy"), g);

  nav_msgs::msg::Odometry o;
  fillHeader(o.header(), "odom");
  o.child_frame_id("base_link");
  fillPose(o.pose().pose(), 3.0);
  for (int i = 0; i < 36; ++i) {
    o.pose().covariance()[i] = 0.01 * i;
    o.twist().covariance()[i] = -0.02 * i;
  }
  o.twist().twist().linear().x(12.0);
  o.twist().twist().angular().z(-0.3);
  EXPECT_EQ(roundTrip<nav_msgs::msg::OdometryPubSubType>(o, "rt/test/odom"), o);
}

TEST_F(RoundTrip, VisualizationMarkerArrayAndOctomap) {
  visualization_msgs::msg::MarkerArray a;
  for (int k = 0; k < 3; ++k) {
    visualization_msgs::msg::Marker mk;
    fillHeader(mk.header(), "odom");
    mk.ns("objects");
    mk.id(k);
    mk.type(k == 0 ? 1 : 0);
    mk.action(k == 2 ? 3 : 0);
    fillPose(mk.pose(), k);
    mk.scale().x(4.5);
    mk.scale().y(1.8);
    mk.scale().z(1.5);
    mk.color().r(1.0f);
    mk.color().a(0.5f);
    mk.lifetime().sec(1);
    mk.frame_locked(true);
    geometry_msgs::msg::Point p;
    p.x(1.0);
    mk.points().push_back(p);
    mk.colors().push_back(mk.color());
    mk.texture_resource("");
    mk.text("car 7");
    mk.mesh_resource("");
    mk.mesh_file().filename("box.stl");
    mk.mesh_use_embedded_materials(false);
    a.markers().push_back(mk);
  }
  EXPECT_EQ(roundTrip<visualization_msgs::msg::MarkerArrayPubSubType>(a, "rt/test/markers"), a);

  octomap_msgs::msg::Octomap om;
  fillHeader(om.header(), "odom");
  om.binary(true);
  om.id("OcTree");
  om.resolution(0.2);
  for (int i = 0; i < 1000; ++i) om.data().push_back(static_cast<std::int8_t>(i * 31));
  EXPECT_EQ(roundTrip<octomap_msgs::msg::OctomapPubSubType>(om, "rt/test/octomap"), om);
}

TEST_F(RoundTrip, SensorMsgsPointCloud2AndRadarMsgsScan) {
  sensor_msgs::msg::PointCloud2 c;
  fillHeader(c.header(), "radar_1");
  c.height(1);
  c.width(4);
  const char* names[] = {"x", "y", "z", "radial_speed", "rcs"};
  for (std::uint32_t i = 0; i < 5; ++i) {
    sensor_msgs::msg::PointField f;
    f.name(names[i]);
    f.offset(4 * i);
    f.datatype(7);
    f.count(1);
    c.fields().push_back(f);
  }
  c.is_bigendian(false);
  c.point_step(20);
  c.row_step(80);
  for (int i = 0; i < 80; ++i) c.data().push_back(static_cast<std::uint8_t>(i));
  c.is_dense(true);
  EXPECT_EQ(roundTrip<sensor_msgs::msg::PointCloud2PubSubType>(c, "rt/test/points"), c);

  radar_msgs::msg::RadarScan s;
  fillHeader(s.header(), "radar_2");
  for (int i = 0; i < 10; ++i) {
    radar_msgs::msg::RadarReturn r;
    r.range(10.0f + i);
    r.azimuth(0.1f * i);
    r.elevation(0.01f);
    r.doppler_velocity(-3.0f);
    r.amplitude(12.0f);
    s.returns().push_back(r);
  }
  EXPECT_EQ(roundTrip<radar_msgs::msg::RadarScanPubSubType>(s, "rt/test/returns"), s);
}

}  // namespace
