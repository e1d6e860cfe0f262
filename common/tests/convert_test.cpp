// The conversions of common/dds/convert.h, each message's one conversion:
// RobotStatus_ into the readers' RobotStatus, reported modes both ways, victim
// labels both ways and registry records, grid geometry both ways. No DDS traffic: messages are built and read in memory.
#include <gtest/gtest.h>

#include "common/dds/convert.h"

namespace usar::dds {
namespace {

namespace msg = usar_msgs::msg::dds_;

TEST(Convert, RobotStatusCarriesWhatItsReadersUse) {
  msg::RobotStatus_ m;
  m.robot_id("robot_3");
  m.tick(42);
  m.stamp(to_msg(SimTime::from_ms(4200)));
  m.pose(to_msg(Pose2D{1.5, -2.0, 0.25}));
  m.mode(msg::MODE_WEIGHTED);
  m.behaviour("explore");
  m.fsm_state("approach");
  m.linear(0.4);
  m.angular(-0.1);
  m.stop_reason("stale sensors");
  m.waypoints().push_back(to_point({1.0, 2.0}));
  m.waypoints().push_back(to_point({3.0, 4.0}));
  m.map_seq(17);
  m.operator_input_age(2.5);
  const RobotStatus s = from_msg(m);
  EXPECT_EQ(s.robot_id, "robot_3");
  EXPECT_EQ(s.tick, 42u);
  EXPECT_EQ(s.stamp, SimTime::from_ms(4200));
  EXPECT_DOUBLE_EQ(s.pose.x, 1.5);
  EXPECT_DOUBLE_EQ(s.pose.y, -2.0);
  EXPECT_DOUBLE_EQ(s.pose.theta, 0.25);
  EXPECT_EQ(s.mode, ControlMode::kWeighted);
  EXPECT_EQ(s.behaviour, "explore");
  EXPECT_EQ(s.fsm_state, "approach");
  EXPECT_DOUBLE_EQ(s.linear, 0.4);
  EXPECT_DOUBLE_EQ(s.angular, -0.1);
  EXPECT_EQ(s.stop_reason, "stale sensors");
  ASSERT_EQ(s.waypoints.size(), 2u);
  EXPECT_EQ(s.waypoints[1], Vec2(3.0, 4.0));
  EXPECT_EQ(s.map_seq, 17u);
  EXPECT_DOUBLE_EQ(s.operator_input_age, 2.5);
}

TEST(Convert, ModesRoundTripAndAValueOutsideTheFiveReadsUnknown) {
  for (ControlMode c : {ControlMode::kAutonomous, ControlMode::kTeleoperated, ControlMode::kWeighted,
                        ControlMode::kBehaviourSwitching, ControlMode::kBehaviourWeighting, ControlMode::kUnknown})
    EXPECT_EQ(from_msg(to_msg(c)), c) << control_mode_name(c);
  EXPECT_EQ(from_msg(msg::MODE_BEHAVIOUR_SWITCHING), ControlMode::kBehaviourSwitching);
  EXPECT_EQ(from_msg(static_cast<msg::Mode_>(7)), ControlMode::kUnknown);
  EXPECT_EQ(to_msg(ControlMode::kUnknown), kUnknownMode);
  EXPECT_STREQ(control_mode_name(ControlMode::kBehaviourWeighting), "behaviour_weighting");
  EXPECT_STREQ(control_mode_name(ControlMode::kUnknown), "unknown");
}

TEST(Convert, VictimLabelsRoundTripAndARegistryRecordCarriesWhatItsReadersUse) {
  for (VictimLabel l : {VictimLabel::kUnknown, VictimLabel::kReal, VictimLabel::kNegative})
    EXPECT_EQ(from_msg(to_msg(l)), l);
  EXPECT_EQ(from_msg(static_cast<msg::VictimLabel_>(9)), VictimLabel::kUnknown);
  msg::VictimRecord_ m;
  m.victim_id(12);
  m.position(to_point({4.5, 6.0}));
  m.label(msg::LABEL_NEGATIVE);
  m.first_seen(to_msg(SimTime::from_ms(1000)));
  m.labelled_at(to_msg(SimTime::from_ms(2500)));
  const RegistryRecord r = from_msg(m);
  EXPECT_EQ(r.victim_id, 12u);
  EXPECT_EQ(r.position, Vec2(4.5, 6.0));
  EXPECT_EQ(r.label, VictimLabel::kNegative);
  EXPECT_EQ(decided_at(m), SimTime::from_ms(2500)) << "the later of first seen and labelled";
}

TEST(Convert, GridGeometryRoundTripsAndAnOversizedGridReadsInvalid) {
  const GridGeometry g = GridGeometry::covering(-0.5, -0.5, 20.5, 20.5, 0.02);
  const GridGeometry back = from_msg(to_msg(g));
  EXPECT_EQ(back.width, g.width);
  EXPECT_EQ(back.height, g.height);
  EXPECT_EQ(back.origin_x, g.origin_x);
  EXPECT_EQ(back.origin_y, g.origin_y);
  EXPECT_EQ(back.resolution, static_cast<double>(static_cast<float>(g.resolution)));  // a float on the wire
  EXPECT_EQ(from_msg(to_msg(back)), back) << "what was read from the wire goes out and reads back the same";
  msg::GridInfo_ huge = to_msg(g);
  huge.width(3000000000u);
  EXPECT_FALSE(from_msg(huge).valid());
}

}  // namespace
}  // namespace usar::dds
