// Converters between core types and messages: exact values, quantisation bounds, and refusals.
#include <gtest/gtest.h>

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <vector>

#include "rdogm/convert/convert.hpp"
#include "rdogm_msgs/msg/RadarScanPubSubTypes.h"

namespace {

using namespace rdogm;

GridSnapshot smallGrid() {
  GridSnapshot g;
  g.timestamp_us = 156862647501;
  g.sensor_id = 2;
  g.width = 3;
  g.height = 2;
  g.resolution_m = 0.2;
  g.origin_x_m = -172.3;
  g.origin_y_m = -228.5;
  g.ego = {-172.0, -226.5, 2.1, 8.0, -0.05};
  // cell 0: unknown most probable; 1: free; 2: static; 3: dynamic; 4: tie unknown/static; 5: mixed
  g.p_unknown = {0.7f, 0.1f, 0.1f, 0.1f, 0.4f, 0.0f};
  g.p_free = {0.1f, 0.8f, 0.1f, 0.1f, 0.2f, 0.5f};
  g.p_static = {0.1f, 0.05f, 0.6f, 0.1f, 0.4f, 0.25f};
  g.p_dynamic = {0.1f, 0.05f, 0.2f, 0.7f, 0.0f, 0.25f};
  g.vel_cells = {3, 5};
  g.mean_vx = {8.33f, -1.0f};
  g.mean_vy = {0.1f, 1.2f};
  g.var_vx = {0.5f, 0.25f};
  g.var_vy = {0.4f, 0.3f};
  g.cov_vxy = {0.01f, -0.02f};
  g.num_particles = 321;
  return g;
}

TEST(ConvertTime, MicrosecondsToRosTimeAndBackIncludingNegative) {
  const auto t = convert::toRosTime(156862647501);
  EXPECT_EQ(t.sec(), 156862);
  EXPECT_EQ(t.nanosec(), 647501000u);
  EXPECT_EQ(convert::fromRosTime(t), 156862647501);
  const auto n = convert::toRosTime(-1);
  EXPECT_EQ(n.sec(), -1);
  EXPECT_EQ(n.nanosec(), 999999000u);
  EXPECT_EQ(convert::fromRosTime(n), -1);
}

TEST(ConvertRadarScan, CoreToMessageToCoreKeepsEveryFieldToFloatPrecision) {
  RadarScanData s;
  s.timestamp_us = 156862659751;
  s.sensor = {2, 3.86, -0.70, -0.436185662, 1.2217, 100.0, 0.5, 0.0175, 0.15, 0.1};
  s.ego = {-174.2, -237.5, 1.9, 8.6, 0.02};
  s.detections.push_back({10.533686, 5.161779, 8.882484, 1.156905, -7.361293, 0.244834, 0.101503});
  rdogm_msgs::msg::RadarScan m;
  convert::toMsg(s, m);
  EXPECT_EQ(m.header().frame_id(), "radar_2");
  EXPECT_EQ(m.sensor_id(), 2u);
  RadarScanData back;
  EXPECT_EQ(convert::fromMsg(m, back), "");
  EXPECT_EQ(back.timestamp_us, s.timestamp_us);
  EXPECT_EQ(back.sensor.id, 2);
  EXPECT_DOUBLE_EQ(back.sensor.yaw_rad, -0.436185662);  // double on the wire
  EXPECT_DOUBLE_EQ(back.ego.x_m, -174.2);
  ASSERT_EQ(back.detections.size(), 1u);
  EXPECT_NEAR(back.detections[0].range_rate_compensated_mps, 0.244834, 1e-6);
  EXPECT_NEAR(back.detections[0].x_m, 10.533686, 1e-5);
  EXPECT_NEAR(back.detections[0].rcs_dbsm, 0.101503, 1e-6);
}

TEST(ConvertRadarScan, RefusesNonFiniteEgoStateAndBadCoverage) {
  RadarScanData s;
  s.sensor.id = 1;
  rdogm_msgs::msg::RadarScan m;
  convert::toMsg(s, m);
  RadarScanData back;
  m.ego_yaw(std::nan(""));
  EXPECT_EQ(convert::fromMsg(m, back), "non-finite ego state");
  m.ego_yaw(0.0);
  m.fov_half_angle(0.0f);
  EXPECT_NE(convert::fromMsg(m, back).find("invalid sensor coverage"), std::string::npos);
  m.fov_half_angle(1.0f);
  m.max_range(0.1f);
  EXPECT_NE(convert::fromMsg(m, back).find("invalid sensor coverage"), std::string::npos);
}

TEST(ConvertGrid, ProbabilitiesQuantiseTo255StepsAndRoundTripWithinHalfAStep) {
  const GridSnapshot g = smallGrid();
  rdogm_msgs::msg::DynamicGrid m;
  convert::toMsg(g, m);
  EXPECT_EQ(m.header().frame_id(), "odom");
  EXPECT_EQ(m.p_unknown()[0], 179);  // round(0.7 * 255) = 178.5 -> 179
  EXPECT_EQ(m.p_dynamic()[3], 179);
  EXPECT_EQ(m.p_free()[1], 204);     // 0.8 * 255
  EXPECT_EQ(m.width(), 3u);
  EXPECT_EQ(m.num_particles(), 321u);
  EXPECT_NEAR(m.ego_pose().orientation().z(), std::sin(1.05), 1e-12);
  GridSnapshot back;
  ASSERT_EQ(convert::fromMsg(m, back), "");
  EXPECT_EQ(back.timestamp_us, g.timestamp_us);
  EXPECT_NEAR(back.ego.yaw_rad, 2.1, 1e-12);
  EXPECT_DOUBLE_EQ(back.origin_x_m, -172.3);
  for (std::size_t i = 0; i < 6; ++i) {
    EXPECT_NEAR(back.p_unknown[i], g.p_unknown[i], 0.5 / 255 + 1e-6);
    EXPECT_NEAR(back.p_static[i], g.p_static[i], 0.5 / 255 + 1e-6);
  }
  EXPECT_EQ(back.vel_cells, g.vel_cells);
  EXPECT_EQ(back.mean_vx, g.mean_vx);
  EXPECT_EQ(back.cov_vxy, g.cov_vxy);
}

TEST(ConvertGrid, RefusesInconsistentMessages) {
  rdogm_msgs::msg::DynamicGrid m;
  convert::toMsg(smallGrid(), m);
  GridSnapshot back;
  auto bad = m;
  bad.p_free().pop_back();
  EXPECT_EQ(convert::fromMsg(bad, back), "probability arrays do not have width x height entries");
  bad = m;
  bad.vel_cells()[1] = 6;
  EXPECT_EQ(convert::fromMsg(bad, back), "velocity cell index 6 outside the grid");
  bad = m;
  bad.mean_vy().pop_back();
  EXPECT_EQ(convert::fromMsg(bad, back), "velocity arrays differ in length");
  bad = m;
  bad.width(0);
  EXPECT_NE(convert::fromMsg(bad, back).find("out of range"), std::string::npos);
}

TEST(ConvertOccupancy, UnknownMostProbableIsMinusOneElseHundredTimesOccupied) {
  nav_msgs::msg::OccupancyGrid m;
  convert::toOccupancyGrid(smallGrid(), m);
  ASSERT_EQ(m.data().size(), 6u);
  EXPECT_EQ(m.data()[0], -1);
  EXPECT_EQ(m.data()[1], 10);   // 0.05 + 0.05
  EXPECT_EQ(m.data()[2], 80);   // 0.6 + 0.2
  EXPECT_EQ(m.data()[3], 80);   // 0.1 + 0.7
  EXPECT_EQ(m.data()[4], -1);   // a tie with unknown counts as unknown
  EXPECT_EQ(m.data()[5], 50);
  EXPECT_EQ(m.info().width(), 3u);
  EXPECT_FLOAT_EQ(m.info().resolution(), 0.2f);
  EXPECT_DOUBLE_EQ(m.info().origin().position().y(), -228.5);
  EXPECT_DOUBLE_EQ(m.info().origin().orientation().w(), 1.0);
}

TEST(ConvertObjects, RoundTripAndMarkersStartWithDeleteAll) {
  std::vector<ObjectState> objs(2);
  objs[0] = {7, ObjectClass::kCar, 0.8, -170.0, -220.0, 8.3, 0.0, 4.5, 1.8, 0.0, 2.0, 120};
  objs[1] = {9, ObjectClass::kPedestrian, 0.4, -160.0, -221.0, 0.0, 1.4, 0.6, 0.6, 1.57, 0.5, 30};
  rdogm_msgs::msg::DynamicObjectArray m;
  convert::toMsg(objs, 156862647501, m);
  EXPECT_EQ(m.objects()[1].class_name(), "pedestrian");
  EXPECT_EQ(m.objects()[1].class_id(), 3);
  std::vector<ObjectState> back;
  std::int64_t ts = 0;
  ASSERT_EQ(convert::fromMsg(m, back, ts), "");
  EXPECT_EQ(ts, 156862647501);
  ASSERT_EQ(back.size(), 2u);
  EXPECT_EQ(back[1].id, 9u);
  EXPECT_EQ(back[1].cls, ObjectClass::kPedestrian);
  EXPECT_DOUBLE_EQ(back[0].x_m, -170.0);
  EXPECT_NEAR(back[0].vx_mps, 8.3, 1e-6);
  m.objects()[0].class_id(7);
  EXPECT_NE(convert::fromMsg(m, back, ts).find("unknown class id 7"), std::string::npos);

  visualization_msgs::msg::MarkerArray markers;
  convert::toMarkers(objs, 156862647501, markers);
  ASSERT_EQ(markers.markers().size(), 1u + 3u * 2u);
  EXPECT_EQ(markers.markers()[0].action(), 3);  // DELETEALL: vanished objects leave no marker
  EXPECT_EQ(markers.markers()[1].type(), 1);    // CUBE
  EXPECT_DOUBLE_EQ(markers.markers()[1].scale().x(), 4.5);
  EXPECT_EQ(markers.markers()[2].type(), 0);    // ARROW
  EXPECT_NEAR(markers.markers()[2].scale().x(), 8.3, 1e-9);
  EXPECT_EQ(markers.markers()[6].text(), "pedestrian 9");
  // No objects: still one DELETEALL, so the last boxes disappear in rviz2.
  convert::toMarkers({}, 156862647501, markers);
  ASSERT_EQ(markers.markers().size(), 1u);
  EXPECT_EQ(markers.markers()[0].action(), 3);
}

// tests/fuzz fuzz_radar_scan, crash-4e363dc5: a sample on rt/radar/scan whose first CDR byte is
// not 0. Fast CDR throws BadParamException, which the generated RadarScanPubSubType::deserialize
// did not catch; Fast DDS 2.9 calls it inside DataReader::take_next_sample without a try, so the
// exception ended dogm_node. With idl/patch_type_support.cmake the type support refuses the bytes
// and leaves a default message, which fromMsg refuses like any scan without coverage.
TEST(ConvertRadarScan, MalformedCdrSampleIsRefusedByTheTypeSupportAndThenByFromMsg) {
  RadarScanData s;
  s.timestamp_us = 100022342;
  s.sensor = {3, 3.6, -0.8, -0.785, 1.309, 70.0, 0.3, 0.0175, 0.15, 0.1};
  s.ego = {250.0, -120.0, 0.61, 1.5, 0.0};
  s.detections.push_back({3.3, -3.8, 3.0, -0.88, 0.05, -0.1, 12.5});
  rdogm_msgs::msg::RadarScan m;
  convert::toMsg(s, m);
  rdogm_msgs::msg::RadarScanPubSubType type;
  eprosima::fastrtps::rtps::SerializedPayload_t payload(type.getSerializedSizeProvider(&m)());
  ASSERT_TRUE(type.serialize(&m, &payload));
  rdogm_msgs::msg::RadarScan back;
  ASSERT_TRUE(type.deserialize(&payload, &back));  // the well-formed sample
  EXPECT_EQ(back.sensor_id(), 3u);
  ASSERT_EQ(back.detections().size(), 1u);

  payload.data[0] = 0x01;  // encapsulation: the first byte must be 0
  bool accepted = true;
  EXPECT_NO_THROW(accepted = type.deserialize(&payload, &back));
  EXPECT_FALSE(accepted);
  EXPECT_EQ(back.sensor_id(), 0u);  // reset to a default message, nothing half-read
  EXPECT_TRUE(back.detections().empty());
  RadarScanData scan;
  EXPECT_NE(convert::fromMsg(back, scan).find("invalid sensor coverage"), std::string::npos);
}

}  // namespace
