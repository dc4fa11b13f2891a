// Golden CDR bytes: proof of field order and alignment without ROS installed (docs/dds.md).
#include <gtest/gtest.h>

#include <cstdint>
#include <cstring>
#include <vector>

#include <fastdds/rtps/common/SerializedPayload.h>

#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "std_msgs/msg/HeaderPubSubTypes.h"

namespace {

template <class PubSubType>
std::vector<std::uint8_t> serialize(typename PubSubType::type& msg) {
  PubSubType type;
  const std::uint32_t max_size = type.getSerializedSizeProvider(&msg)();
  eprosima::fastrtps::rtps::SerializedPayload_t payload(max_size);
  EXPECT_TRUE(type.serialize(&msg, &payload));
  return std::vector<std::uint8_t>(payload.data, payload.data + payload.length);
}

void appendU32(std::vector<std::uint8_t>& v, std::uint32_t x) {
  for (int i = 0; i < 4; ++i) v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
}
void appendF32(std::vector<std::uint8_t>& v, float f) {
  std::uint32_t x;
  std::memcpy(&x, &f, 4);
  appendU32(v, x);
}
void appendF64(std::vector<std::uint8_t>& v, double d) {
  std::uint64_t x;
  std::memcpy(&x, &d, 8);
  for (int i = 0; i < 8; ++i) v.push_back(static_cast<std::uint8_t>(x >> (8 * i)));
}

TEST(GoldenBytes, StdMsgsHeaderMatchesTheRos2Encoding) {
  std_msgs::msg::Header h;
  h.stamp().sec(1);
  h.stamp().nanosec(2);
  h.frame_id("map");
  const std::vector<std::uint8_t> expected = {0x00, 0x01, 0x00, 0x00,  // CDR LE encapsulation
                                              0x01, 0x00, 0x00, 0x00,  // sec
                                              0x02, 0x00, 0x00, 0x00,  // nanosec
                                              0x04, 0x00, 0x00, 0x00,  // length incl. NUL
                                              0x6d, 0x61, 0x70, 0x00};
  EXPECT_EQ(serialize<std_msgs::msg::HeaderPubSubType>(h), expected);
}

TEST(GoldenBytes, TwoCellOccupancyGridAlignsOriginDoublesToEightBytes) {
  nav_msgs::msg::OccupancyGrid g;
  g.header().stamp().sec(1);
  g.header().stamp().nanosec(2);
  g.header().frame_id("map");
  g.info().map_load_time().sec(3);
  g.info().map_load_time().nanosec(4);
  g.info().resolution(0.5f);
  g.info().width(2);
  g.info().height(1);
  g.info().origin().position().x(1.0);
  g.info().origin().position().y(2.0);
  g.info().origin().position().z(0.0);
  g.info().origin().orientation().w(1.0);
  g.data({-1, 100});

  std::vector<std::uint8_t> e = {0x00, 0x01, 0x00, 0x00};
  appendU32(e, 1);  // body offset 0: header.stamp.sec
  appendU32(e, 2);  // 4: nanosec
  appendU32(e, 4);  // 8: frame_id length
  e.insert(e.end(), {0x6d, 0x61, 0x70, 0x00});  // 12: "map\0"
  appendU32(e, 3);       // 16: map_load_time.sec
  appendU32(e, 4);       // 20: map_load_time.nanosec
  appendF32(e, 0.5f);    // 24: resolution
  appendU32(e, 2);       // 28: width
  appendU32(e, 1);       // 32: height
  appendU32(e, 0);       // 36: padding, the doubles of origin start at body offset 40
  appendF64(e, 1.0);     // 40: position.x
  appendF64(e, 2.0);     // 48: position.y
  appendF64(e, 0.0);     // 56: position.z
  appendF64(e, 0.0);     // 64: orientation.x
  appendF64(e, 0.0);     // 72: orientation.y
  appendF64(e, 0.0);     // 80: orientation.z
  appendF64(e, 1.0);     // 88: orientation.w
  appendU32(e, 2);       // 96: data length
  e.push_back(0xff);     // 100: -1 (unknown)
  e.push_back(100);      // 101: 100 (occupied)
  const auto got = serialize<nav_msgs::msg::OccupancyGridPubSubType>(g);
  ASSERT_GE(got.size(), e.size());
  EXPECT_EQ(std::vector<std::uint8_t>(got.begin(), got.begin() + static_cast<long>(e.size())), e);
  // Anything after the body can only be alignment padding of the payload.
  for (std::size_t i = e.size(); i < got.size(); ++i) EXPECT_EQ(got[i], 0) << "byte " << i;
  EXPECT_LE(got.size(), e.size() + 3);
}

TEST(GoldenBytes, TypeNamesFollowRos2) {
  EXPECT_STREQ(std_msgs::msg::HeaderPubSubType().getName(), "std_msgs::msg::dds_::Header_");
  EXPECT_STREQ(nav_msgs::msg::OccupancyGridPubSubType().getName(),
               "nav_msgs::msg::dds_::OccupancyGrid_");
}

}  // namespace
