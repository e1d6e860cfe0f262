// The key filter at fleet scale (issue 20): a controller process reads its 250 (or 1,000)
// robots' frames through one key-filtered reader, and a writer in another participant must
// filter for it, which it can only do if discovery carried the whole filter to it.
#include <gtest/gtest.h>
#include <usar_idl/controlPubSubTypes.h>

#include <cstdlib>
#include <stdexcept>

#include "common/dds/topics.h"
#include "common/tests/key_filter_fleet.h"
#include "tests/support/process.h"

namespace usar::dds {
namespace {

namespace fdds = eprosima::fastdds::dds;
namespace msg = usar_msgs::msg::dds_;

DdsConfig test_dds() {
  DdsConfig d;
  d.domain = usar::testing::test_domain();  // the test's domain, as every test's (USAR_DOMAIN)
  return d;
}

using fleet_test::robots;

// One controller process's reader of `n` robots and the sim's writer in another participant.
void expect_writer_filters_for(std::size_t n) {
  fleet_test::DiscoveredFilters seen;  // outlives the participant that calls it
  Participant pub(test_dds(), QosRoles{}, TimeScale{}, "key_filter_fleet_pub");
  ASSERT_EQ(pub.native()->set_listener(&seen, fdds::StatusMask::none()), ReturnCode_t::RETCODE_OK);
  Participant sub(test_dds(), QosRoles{}, TimeScale{}, "key_filter_fleet_sub");
  fleet_test::expect_writer_filters_for<msg::VelocityCommand_PubSubType>(pub, seen, sub, topic::kCmdVel, n);
}

TEST(KeyFilterFleet, AWriterInAnotherParticipantFiltersForTenRobots) { expect_writer_filters_for(10); }
TEST(KeyFilterFleet, AWriterInAnotherParticipantFiltersFor250Robots) { expect_writer_filters_for(250); }
TEST(KeyFilterFleet, AWriterInAnotherParticipantFiltersFor1000Robots) { expect_writer_filters_for(1000); }
TEST(KeyFilterFleet, AWriterInAnotherParticipantFiltersFor2000Robots) { expect_writer_filters_for(2000); }

TEST(KeyFilterFleet, AFilterTooLargeForDiscoveryIsRefusedRatherThanAnnouncedWithoutIt) {
  Participant sub(test_dds(), QosRoles{}, TimeScale{}, "key_filter_fleet_refuse");
  Reader<msg::VelocityCommand_PubSubType>::Options o;
  o.keys = robots(2500);  // 105 parameters: a remote writer would parse none of them
  EXPECT_THROW(Reader<msg::VelocityCommand_PubSubType>(sub, topic::kCmdVel, o), std::runtime_error);
  o.keys = robots(2000);  // the control: 84 parameters fit
  EXPECT_NO_THROW(Reader<msg::VelocityCommand_PubSubType>(sub, topic::kCmdVel, o));
}

}  // namespace
}  // namespace usar::dds
