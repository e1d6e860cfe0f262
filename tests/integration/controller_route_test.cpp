// The bridge's first forward to a controller is never lost (docs/operator-api.md, "After a
// controller starts"; issue 21 "replies that always arrive"): a controller whose status the
// bridge has, but whose command reader has not matched the bridge's writer yet, gets the command
// once it has. The fake controllers here make that order certain (status first, the command
// reader only after the bridge has the command), so without the hold every command below is lost
// (the bridge's "did not answer", 10 s after); hmi_bridge/tests/route_gate_test.cpp is the control case with
// the hold switched off. Also: ScriptedOperator::until_accepted sends nothing after its deadline.
#include <gtest/gtest.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>

#include <chrono>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"
#include "tests/support/scripted_operator.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using testing::All;
using testing::kEventDeadline;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

// A controller as the bridge sees one: a participant publishing robot_1's status and, once
// open_commands() is called, reading its mode commands and answering them.
struct FakeController {
  FakeController(const Profile& p, const std::string& name)
      : participant(p.dds, p.qos, p.time_scale(), name), status(participant, dds::topic::kStatus) {}

  // robot_1's status until the bridge's reader has it (acknowledged).
  bool publish_status() {
    if (!wait_until([&] { return status.matched() > 0; }, kEventDeadline)) return false;
    msg::RobotStatus_ s;
    s.robot_id("robot_1");
    s.mode(msg::MODE_WEIGHTED);
    status.write(s);
    return testing::acknowledged(status);
  }
  void open_commands() {
    modes = std::make_unique<All<msg::ModeCommand_PubSubType>>(participant, dds::topic::kRobotMode);
    replies = std::make_unique<dds::Writer<msg::CommandReply_PubSubType>>(participant, dds::topic::kRobotReplies);
  }
  bool got(const std::string& id) const {
    return modes && modes->wait_for([&](const msg::ModeCommand_& m) { return m.command_id() == id; }, 0ms).has_value();
  }
  // Accepts command `id` (its reply writer matched first: the topic is volatile).
  bool accept(const std::string& id) {
    if (!wait_until([&] { return replies->matched() > 0; }, kEventDeadline)) return false;
    msg::CommandReply_ r;
    r.command_id(id);
    r.operator_id("route-test");
    r.robot_id("robot_1");
    r.command_kind("mode");
    r.status(msg::REPLY_ACCEPTED);
    return replies->write(r);
  }

  dds::Participant participant;
  dds::Writer<msg::RobotStatus_PubSubType> status;
  std::unique_ptr<All<msg::ModeCommand_PubSubType>> modes;
  std::unique_ptr<dds::Writer<msg::CommandReply_PubSubType>> replies;
};

class ControllerRouteTest : public ::testing::Test {
 protected:
  void SetUp() override {
    // A held command waits at most hmi.reply_timeout_s: 10 s here, so that a new reader's
    // discovery on a loaded machine (it took > 1 s here at load 27) stays within it.
    std::vector<std::string> a{"--profile", "default", "--set", "hmi.reply_timeout_s=10"};
    for (const auto& o : testing::port_overrides()) a.push_back(o);
    bridge_ = std::make_unique<Process>("route_bridge", "usar_bridge", a);
    profile_ = load_profile("default");
    operator_ = std::make_unique<dds::Participant>(profile_.dds, profile_.qos, profile_.time_scale(), "route_operator");
    mode_ = std::make_unique<dds::Writer<msg::ModeCommand_PubSubType>>(*operator_, dds::topic::kOpMode);
    replies_ = std::make_unique<All<msg::CommandReply_PubSubType>>(*operator_, dds::topic::kOpReplies);
    ASSERT_TRUE(wait_until([&] { return mode_->matched() > 0 && replies_->matched() > 0; }, kEventDeadline))
        << bridge_->output();
  }

  // Sends a mode command for robot_1 and waits until the bridge has it (acknowledged).
  std::string send(int n) {
    msg::ModeCommand_ m;
    m.command_id("route-" + std::to_string(n));
    m.operator_id("route-test");
    m.robot_id("robot_1");
    m.action(msg::MODE_ACTION_SET_WEIGHT);
    m.autonomy_weight(0.25 + 0.1 * n);
    mode_->write(m);
    EXPECT_TRUE(testing::acknowledged(*mode_)) << bridge_->output();
    return m.command_id();
  }
  std::optional<msg::CommandReply_> reply(const std::string& id, std::chrono::milliseconds within = kEventDeadline) {
    return replies_->wait_for([&](const msg::CommandReply_& r) { return r.command_id() == id; }, within);
  }

  std::unique_ptr<Process> bridge_;
  Profile profile_;
  std::unique_ptr<dds::Participant> operator_;
  std::unique_ptr<dds::Writer<msg::ModeCommand_PubSubType>> mode_;
  std::unique_ptr<All<msg::CommandReply_PubSubType>> replies_;
};

// Four starts of robot_1's controller, each a new participant. Each start: its status reaches the
// bridge, the operator's first command reaches the bridge, then the controller's command reader
// is created. The previous controller stays up (its readers matched, as a killed one's stay until
// its lease runs out) until the new one answered: the bridge must hold for the new participant,
// not send to the old one.
TEST_F(ControllerRouteTest, TheFirstCommandSentWhenTheBridgeHasAControllersStatusIsAcceptedAfterEveryStart) {
  std::unique_ptr<FakeController> previous;
  for (int start = 0; start < 4; ++start) {
    auto controller = std::make_unique<FakeController>(profile_, "route_controller_" + std::to_string(start));
    ASSERT_TRUE(controller->publish_status()) << "start " << start << "\n" << bridge_->output();
    const std::string id = send(start);
    controller->open_commands();
    // Either the new controller gets the command, or the bridge gives up on it (10 s).
    ASSERT_TRUE(wait_until([&] { return controller->got(id) || reply(id, 0ms); }, kEventDeadline))
        << "start " << start << "\n" << bridge_->output();
    ASSERT_TRUE(controller->got(id)) << "start " << start << ": the command was lost; the bridge replied '"
                                     << reply(id)->reason() << "'\n" << bridge_->output();
    ASSERT_TRUE(controller->accept(id));
    const auto r = reply(id);
    ASSERT_TRUE(r) << "start " << start << "\n" << bridge_->output();
    EXPECT_EQ(r->status(), msg::REPLY_ACCEPTED) << "start " << start << ": " << r->reason();
    previous = std::move(controller);
  }
}

// The route is the status publisher's: a reader of another participant on the command topic (a
// recorder, a test) does not make it up. The held command expires with the reason that says so.
TEST_F(ControllerRouteTest, AReaderOfAnotherParticipantIsNoRouteAndTheReplySaysTheControllerIsNotReachable) {
  FakeController status_only(profile_, "route_status_only");
  FakeController bystander(profile_, "route_bystander");
  bystander.open_commands();
  ASSERT_TRUE(status_only.publish_status()) << bridge_->output();
  const std::string id = send(0);
  const auto r = reply(id);
  ASSERT_TRUE(r) << bridge_->output();
  EXPECT_EQ(r->status(), msg::REPLY_REJECTED);
  EXPECT_EQ(r->reason(),
            "robot_1's controller is not reachable yet (no matched reader) after 10 s; the command was not sent");
  EXPECT_FALSE(bystander.got(id)) << "held, never written";
}

// until_accepted() gives up at its deadline without one more attempt after it.
TEST(ScriptedOperatorUntilAccepted, SendsNothingAfterItsDeadline) {
  const Profile profile = load_profile("default");
  dds::Participant p(profile.dds, profile.qos, profile.time_scale(), "until_accepted");
  testing::ScriptedOperatorOptions o;
  o.deadline = 250ms;
  testing::ScriptedOperator op(p, "until-accepted", o);
  std::vector<std::chrono::steady_clock::time_point> sends;
  const auto r = op.until_accepted([&] {
    sends.push_back(std::chrono::steady_clock::now());
    std::this_thread::sleep_for(100ms);  // as long as a refusal takes to come back
    msg::CommandReply_ refused;
    refused.status(msg::REPLY_REJECTED);
    return std::optional<msg::CommandReply_>(refused);
  });
  EXPECT_FALSE(r);
  ASSERT_FALSE(sends.empty());
  // The first send follows the start of the deadline at once: each send began within it.
  for (const auto& t : sends) EXPECT_LT(t - sends.front(), o.deadline) << sends.size() << " sends";
}

}  // namespace
}  // namespace usar
