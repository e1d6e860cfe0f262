// Interoperability with a second DDS vendor: a Cyclone DDS program whose types
// come from the same idl/ (via idlc) reads a robot's status published by the
// Fast DDS services, and drives a robot with velocity commands the Fast DDS
// simulation accepts.
#include <gtest/gtest.h>
#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <cmath>

#include "system/profile/profile.h"
#include "tests/interop/operator_services.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using testing::Latest;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

TEST(CycloneInterop, CycloneReadsARobotStatusPublishedByFastDds) {
  const std::vector<std::string> common{"--profile", "default"};
  Process sim("cyc_sim", "usar_sim", common);
  auto args = common;
  args.insert(args.end(), {"--robots", "robot_1"});
  Process controller("cyc_controller", "usar_controller", args);
  Process cyclone("cyc_reader", "cyclone_peer", {"read-status", "30"});
  const int rc = cyclone.wait(40s);
  // The peer is this test's own program: its exit code says whether it read a status, and its
  // output lines are its report of what it decoded (the interface between it and this test).
  EXPECT_EQ(rc, 0) << cyclone.output() << "\n--- controller ---\n" << controller.output();
  EXPECT_NE(cyclone.output().find("cyclone read status: robot_id=robot_1"), std::string::npos) << cyclone.output();
  // The thesis's explore behaviour is a two-state FSM: explore, or approach once a
  // victim is in view (the generated world may start robot_1 next to one).
  const bool decoded = cyclone.output().find("behaviour=explore") != std::string::npos ||
                       cyclone.output().find("behaviour=approach") != std::string::npos;
  EXPECT_TRUE(decoded) << cyclone.output();
}

TEST(CycloneInterop, FastDdsSimulationObeysACycloneVelocityCommand) {
  const Profile profile = load_profile("default");
  dds::Participant observer(profile.dds, profile.qos, profile.time_scale(), "cyc_test_observer");
  Latest<msg::GroundTruthRobot_PubSubType> truth(observer, dds::topic::kTruthRobots,
                                                  [](const msg::GroundTruthRobot_& t) { return t.robot_id(); });
  Process sim("cyc_sim2", "usar_sim", {"--profile", "default"});
  ASSERT_TRUE(wait_until([&] { return truth.has("robot_2"); }, 20s)) << sim.output();
  const auto start = truth.get("robot_2").pose();
  Process cyclone("cyc_writer", "cyclone_peer", {"write-cmd", "robot_2", "20", "0.3"});
  const bool moved = wait_until(
      [&] {
        const auto p = truth.get("robot_2").pose();
        return std::hypot(p.x() - start.x(), p.y() - start.y()) > 0.2;
      },
      25s);
  EXPECT_TRUE(moved) << "robot_2 did not move\n" << cyclone.output() << "\n--- sim ---\n" << sim.output();
}

TEST(CycloneInterop, CycloneDrivesTheOperatorApiAndGetsReplies) {
  testing::OperatorServices services("cyc_op");
  ASSERT_TRUE(services.ready()) << services.logs();
  Process cyclone("cyc_operator", "cyclone_peer", {"operator-api", "robot_1", "40"});
  const int rc = cyclone.wait(60s);
  // The peer's exit code says the waypoint and the gain were accepted and the bad joystick
  // refused; its lines (one per reply) are its report to this test of the replies' fields.
  const std::string out = cyclone.output();
  EXPECT_EQ(rc, 0) << out << "\n" << services.logs();
  EXPECT_NE(out.find("reply cyc-wp-1: accepted"), std::string::npos) << out;
  EXPECT_NE(out.find("reply cyc-gain-1: accepted"), std::string::npos) << out;
  EXPECT_NE(out.find("reply cyc-bad-1: rejected: forward = nan is not a finite number"), std::string::npos) << out;
}

}  // namespace
}  // namespace usar
