// The walking skeleton end to end over DDS: a robot moves in the simulation
// because its controller commanded it, and only then.
#include <gtest/gtest.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <algorithm>
#include <cmath>

#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using testing::kEventDeadline;
using testing::Latest;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

double moved(const msg::Pose2D_& a, const msg::Pose2D_& b) { return std::hypot(a.x() - b.x(), a.y() - b.y()); }

TEST(WalkingSkeleton, RobotMovesBecauseItsControllerCommandsIt) {
  const Profile profile = load_profile("default");  // USAR_DOMAIN isolates this test
  const std::vector<std::string> common{"--profile", "default", "--set", "sim.clock.speed=3"};
  dds::Participant observer(profile.dds, profile.qos, profile.time_scale(), "skeleton_test_observer");
  Latest<msg::GroundTruthRobot_PubSubType> truth(observer, dds::topic::kTruthRobots,
                                                  [](const msg::GroundTruthRobot_& t) { return t.robot_id(); });
  Latest<msg::RobotStatus_PubSubType> status(observer, dds::topic::kStatus,
                                              [](const msg::RobotStatus_& s) { return s.robot_id(); });

  Process sim("skeleton_sim", "usar_sim", common);
  ASSERT_TRUE(wait_until([&] { return truth.has("robot_1") && truth.has("robot_2"); }, kEventDeadline)) << sim.output();
  const auto start1 = truth.get("robot_1").pose();
  const auto start2 = truth.get("robot_2").pose();
  // Both robots' truth has reached tick `t` (the sim publishes it every tick).
  auto truth_through = [&](std::uint64_t t) {
    return wait_until([&] { return truth.get("robot_1").tick() >= t && truth.get("robot_2").tick() >= t; }, kEventDeadline);
  };

  // Without a controller nothing moves: 45 ticks (4.5 s of sim time) later both are where they were.
  ASSERT_TRUE(truth_through(std::max(truth.get("robot_1").tick(), truth.get("robot_2").tick()) + 45)) << sim.output();
  EXPECT_LT(moved(truth.get("robot_1").pose(), start1), 0.005);
  EXPECT_LT(moved(truth.get("robot_2").pose(), start2), 0.005);

  // With robot_1's controller, robot_1 drives away; robot_2 (no controller) stays put.
  auto args = common;
  args.insert(args.end(), {"--robots", "robot_1"});
  Process controller("skeleton_controller", "usar_controller", args);
  ASSERT_TRUE(wait_until([&] { return moved(truth.get("robot_1").pose(), start1) > 0.3; }, kEventDeadline))
      << "robot_1 did not move\n--- sim ---\n" << sim.output() << "\n--- controller ---\n" << controller.output();
  ASSERT_TRUE(truth_through(truth.get("robot_1").tick())) << "robot_2's truth of the same tick";
  EXPECT_LT(moved(truth.get("robot_2").pose(), start2), 0.005);
  // The status reader matches the controller's writer on its own schedule: robot_1 can be
  // seen moving (in the truth stream) before its first status has reached this observer.
  // robot_2 has none: its status would come from the same controller writer as robot_1's.
  ASSERT_TRUE(wait_until([&] { return status.has("robot_1"); }, kEventDeadline)) << controller.output();
  EXPECT_FALSE(status.has("robot_2"));
  // The FSM runs the active behaviour (explore) unless it is approaching an object of interest.
  const auto st = status.get("robot_1");
  EXPECT_EQ(st.behaviour(), st.fsm_state() == "approach" ? "approach" : "explore") << st.fsm_state();

  EXPECT_EQ(controller.stop(), 0) << controller.output();
  EXPECT_EQ(sim.stop(), 0) << sim.output();
}

}  // namespace
}  // namespace usar
