// A reader that joins after the map was written still gets the last map (reliable + transient
// local + keep last 1), and only the last one.
#include <gtest/gtest.h>

#include <fastrtps/xmlparser/XMLProfileManager.h>

#include "dds_test_util.hpp"
#include "nav_msgs/msg/OccupancyGridPubSubTypes.h"
#include "rdogm/dds/endpoint.hpp"
#include "rdogm/dds/topics.hpp"

namespace {

using GridType = nav_msgs::msg::OccupancyGridPubSubType;

TEST(LateJoiner, ReaderCreatedAfterThreeWritesGetsOnlyTheLastMap) {
  eprosima::fastrtps::LibrarySettingsAttributes lib;
  lib.intraprocess_delivery = eprosima::fastrtps::INTRAPROCESS_OFF;
  eprosima::fastrtps::xmlparser::XMLProfileManager::library_settings(lib);

  rdogm::dds::ParticipantOptions o;
  o.domain_id = rdogm::test::testDomain();
  o.profiles_file = rdogm::test::profile("loopback_udp.xml");
  o.name = "late_joiner_writer";
  rdogm::dds::Participant writer_participant(o);
  rdogm::dds::Writer<GridType> writer(writer_participant, rdogm::dds::topics::kOccupancy,
                                      rdogm::dds::topics::occupancyQos());
  nav_msgs::msg::OccupancyGrid g;
  g.header().frame_id("odom");
  g.info().resolution(0.2f);
  g.info().width(4);
  g.info().height(1);
  g.info().origin().orientation().w(1.0);
  for (int k = 1; k <= 3; ++k) {
    g.header().stamp().sec(k);
    g.data({static_cast<std::int8_t>(k), -1, 0, 100});
    ASSERT_TRUE(writer.write(g));
  }

  o.name = "late_joiner_reader";
  rdogm::dds::Participant reader_participant(o);
  rdogm::dds::Reader<GridType> reader(reader_participant, rdogm::dds::topics::kOccupancy,
                                      rdogm::dds::topics::occupancyQos());
  ASSERT_TRUE(reader.waitForMatch(1, rdogm::test::kMatchTimeout));
  nav_msgs::msg::OccupancyGrid got;
  ASSERT_TRUE(reader.takeWait(got, std::chrono::seconds(10)));
  EXPECT_EQ(got.header().stamp().sec(), 3);
  EXPECT_EQ(got.data(), std::vector<std::int8_t>({3, -1, 0, 100}));
  // Nothing older follows.
  EXPECT_FALSE(reader.takeWait(got, std::chrono::milliseconds(500)));
}

}  // namespace
