// The bad-command table over real DDS: every entry is rejected with the right
// reason, gets exactly one reply, and the fleet is unaffected: the robot (held
// in teleoperated mode, so it moves only on a valid command) stays where it
// is, and the bridge and controller keep running.
#include <gtest/gtest.h>
#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <cmath>
#include <limits>
#include <optional>

#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using testing::All;
using testing::kEventDeadline;
using testing::Latest;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

class OperatorApiTest : public ::testing::Test {
 protected:
  void SetUp() override {
    common_ = {"--profile", "default"};
    for (const auto& o : testing::port_overrides()) common_.push_back(o);
    sim_ = std::make_unique<Process>("opapi_sim", "usar_sim", common_);
    auto ctl = common_;
    ctl.insert(ctl.end(), {"--robots", "robot_1"});
    controller_ = std::make_unique<Process>("opapi_controller", "usar_controller", ctl);
    bridge_ = std::make_unique<Process>("opapi_bridge", "usar_bridge", common_);
    profile_ = load_profile("default");
    p_ = std::make_unique<dds::Participant>(profile_.dds, profile_.qos, profile_.time_scale(), "opapi_test");
    truth_ = std::make_unique<Latest<msg::GroundTruthRobot_PubSubType>>(
        *p_, dds::topic::kTruthRobots, [](const msg::GroundTruthRobot_& t) { return t.robot_id(); });
    status_ = std::make_unique<Latest<msg::RobotStatus_PubSubType>>(
        *p_, dds::topic::kStatus, [](const msg::RobotStatus_& s) { return s.robot_id(); });
    behaviours_ = std::make_unique<Latest<msg::BehaviourSet_PubSubType>>(
        *p_, dds::topic::kBehaviours, [](const msg::BehaviourSet_& b) { return b.robot_id(); });
    replies_ = std::make_unique<All<msg::CommandReply_PubSubType>>(*p_, dds::topic::kOpReplies);
    joystick_ = std::make_unique<dds::Writer<msg::JoystickCommand_PubSubType>>(*p_, dds::topic::kOpJoystick);
    waypoints_ = std::make_unique<dds::Writer<msg::WaypointCommand_PubSubType>>(*p_, dds::topic::kOpWaypoints);
    behaviour_ = std::make_unique<dds::Writer<msg::BehaviourCommand_PubSubType>>(*p_, dds::topic::kOpBehaviour);
    mode_ = std::make_unique<dds::Writer<msg::ModeCommand_PubSubType>>(*p_, dds::topic::kOpMode);
    label_ = std::make_unique<dds::Writer<msg::VictimLabelCommand_PubSubType>>(*p_, dds::topic::kOpLabel);
    alert_ = std::make_unique<dds::Writer<msg::AlertCommand_PubSubType>>(*p_, dds::topic::kOpAlert);
    select_ = std::make_unique<dds::Writer<msg::SelectRobot_PubSubType>>(*p_, dds::topic::kOpSelect);
    ASSERT_TRUE(wait_until([&] { return behaviours_->has("robot_1") && truth_->has("robot_1"); }, kEventDeadline))
        << controller_->output();
    ASSERT_TRUE(wait_until([&] {
      return joystick_->matched() > 0 && waypoints_->matched() > 0 && behaviour_->matched() > 0 && mode_->matched() > 0 &&
             label_->matched() > 0 && alert_->matched() > 0 && select_->matched() > 0 && replies_->matched() > 0;
    }, kEventDeadline)) << bridge_->output();
    // The bridge knows what the table's reasons need, as its own replies show: robot_1's
    // behaviours (else "has not published its behaviours yet") and the arena (else it forwards
    // the waypoint to robot_3, whose controller is not running here, and expires it after 1 s).
    auto no_sprint = with_header<msg::BehaviourCommand_>("");
    no_sprint.action(msg::BEHAVIOUR_SWITCH);
    no_sprint.behaviour("sprint");
    ASSERT_TRUE(replies_with(*behaviour_, no_sprint, "has no behaviour 'sprint'")) << bridge_->output();
    auto far = with_header<msg::WaypointCommand_>("", "robot_3");
    far.action(msg::WAYPOINT_ADD);
    msg::Point2D_ p;
    p.x(500);
    p.y(3);
    far.points().push_back(p);
    ASSERT_TRUE(replies_with(*waypoints_, far, "is outside the arena")) << bridge_->output();
  }

  // Sends `m` under fresh command ids until the bridge's reply to it says `reason`.
  template <class W, class M>
  bool replies_with(W& writer, M m, const std::string& reason) {
    return wait_until([&] {
      const auto r = testing::request(*replies_, [&](const std::string& id) {
        m.command_id(id);
        writer.write(m);
      });
      return r && r->reason().find(reason) != std::string::npos;
    }, kEventDeadline);
  }

  std::optional<msg::CommandReply_> reply(const std::string& id) {
    return replies_->wait_for([&](const msg::CommandReply_& r) { return r.command_id() == id; });
  }
  std::size_t reply_count(const std::string& id) const {
    return replies_->count([&](const msg::CommandReply_& r) { return r.command_id() == id; });
  }
  template <class M>
  static M with_header(const std::string& id, const std::string& robot = "robot_1") {
    M m;
    m.command_id(id);
    m.operator_id("opapi-test");
    m.robot_id(robot);
    return m;
  }

  std::vector<std::string> common_;
  std::unique_ptr<Process> sim_, controller_, bridge_;
  Profile profile_;
  std::unique_ptr<dds::Participant> p_;
  std::unique_ptr<Latest<msg::GroundTruthRobot_PubSubType>> truth_;
  std::unique_ptr<Latest<msg::RobotStatus_PubSubType>> status_;
  std::unique_ptr<Latest<msg::BehaviourSet_PubSubType>> behaviours_;
  std::unique_ptr<All<msg::CommandReply_PubSubType>> replies_;
  std::unique_ptr<dds::Writer<msg::JoystickCommand_PubSubType>> joystick_;
  std::unique_ptr<dds::Writer<msg::WaypointCommand_PubSubType>> waypoints_;
  std::unique_ptr<dds::Writer<msg::BehaviourCommand_PubSubType>> behaviour_;
  std::unique_ptr<dds::Writer<msg::ModeCommand_PubSubType>> mode_;
  std::unique_ptr<dds::Writer<msg::VictimLabelCommand_PubSubType>> label_;
  std::unique_ptr<dds::Writer<msg::AlertCommand_PubSubType>> alert_;
  std::unique_ptr<dds::Writer<msg::SelectRobot_PubSubType>> select_;
};

TEST_F(OperatorApiTest, BadCommandsAreRejectedWithReasonsAndTheFleetIsUnaffected) {
  // Hold robot_1 still: teleoperated, no operator motion.
  auto tele = with_header<msg::ModeCommand_>("mode-tele");
  tele.action(msg::MODE_ACTION_SET_MODE);
  tele.mode(msg::MODE_TELEOPERATED);
  ASSERT_TRUE(mode_->write(tele));
  auto r = reply("mode-tele");
  ASSERT_TRUE(r) << bridge_->output();
  ASSERT_EQ(r->status(), msg::REPLY_ACCEPTED) << r->reason();
  ASSERT_TRUE(wait_until([&] { return status_->get("robot_1").mode() == msg::MODE_TELEOPERATED; }, kEventDeadline));
  // At rest: the sim applies no forward command and the robot stands still.
  ASSERT_TRUE(wait_until([&] {
    const auto t = truth_->get("robot_1");
    return t.commanded_linear() == 0.0 && std::abs(t.speed()) < 1e-3;
  }, kEventDeadline)) << "speed " << truth_->get("robot_1").speed();
  const auto rest = truth_->get("robot_1").pose();

  const double nan = std::numeric_limits<double>::quiet_NaN();
  struct Row {
    std::string id;
    std::function<void()> send;
    std::string reason;
  };
  std::vector<Row> table;
  auto joy = [&](const std::string& id, const std::string& robot, double f, double l, const std::string& why) {
    table.push_back({id, [=] {
                       auto m = with_header<msg::JoystickCommand_>(id, robot);
                       m.forward(f);
                       m.left(l);
                       joystick_->write(m);
                     },
                     why});
  };
  joy("bad-robot", "robot_9", 0.5, 0, "unknown robot 'robot_9'");
  joy("bad-nan", "robot_1", nan, 0, "forward = nan is not a finite number");
  joy("bad-disc", "robot_1", 1.0, 1.0, "outside the unit disc");
  table.push_back({"bad-wp-outside", [&] {
                     auto m = with_header<msg::WaypointCommand_>("bad-wp-outside");
                     m.action(msg::WAYPOINT_ADD);
                     msg::Point2D_ p;
                     p.x(500);
                     p.y(3);
                     m.points().push_back(p);
                     waypoints_->write(m);
                   },
                   "is outside the arena"});
  table.push_back({"bad-wp-many", [&] {
                     auto m = with_header<msg::WaypointCommand_>("bad-wp-many");
                     m.action(msg::WAYPOINT_ADD);
                     msg::Point2D_ p;
                     p.x(3);
                     p.y(3);
                     m.points().assign(1000, p);
                     waypoints_->write(m);
                   },
                   "1000 waypoints in one command; at most 100 allowed"});
  table.push_back({"bad-wp-action", [&] {
                     auto m = with_header<msg::WaypointCommand_>("bad-wp-action");
                     m.action(static_cast<msg::WaypointAction_>(42));
                     waypoints_->write(m);
                   },
                   "malformed command: action = 42 is not a valid value"});
  table.push_back({"bad-behaviour", [&] {
                     auto m = with_header<msg::BehaviourCommand_>("bad-behaviour");
                     m.action(msg::BEHAVIOUR_SWITCH);
                     m.behaviour("sprint");
                     behaviour_->write(m);
                   },
                   "has no behaviour 'sprint'"});
  table.push_back({"bad-gain", [&] {
                     auto m = with_header<msg::BehaviourCommand_>("bad-gain");
                     m.action(msg::BEHAVIOUR_SET_PARAM);
                     m.behaviour("explore");
                     m.schema("avoid_static_obstacles");
                     m.param("gain");
                     m.value(-5);
                     behaviour_->write(m);
                   },
                   "gain = -5 is out of range"});
  table.push_back({"bad-doc", [&] {
                     auto m = with_header<msg::BehaviourCommand_>("bad-doc");
                     m.action(msg::BEHAVIOUR_LOAD);
                     m.document(std::string(200000, 'x'));
                     behaviour_->write(m);
                   },
                   "bytes; at most 65536 allowed"});
  table.push_back({"bad-weight", [&] {
                     auto m = with_header<msg::ModeCommand_>("bad-weight");
                     m.action(msg::MODE_ACTION_SET_WEIGHT);
                     m.autonomy_weight(2.0);
                     mode_->write(m);
                   },
                   "autonomy_weight 2 is out of range (allowed: 0 .. 1)"});
  table.push_back({"bad-label", [&] {
                     msg::VictimLabelCommand_ m;
                     m.command_id("bad-label");
                     m.operator_id("opapi-test");
                     m.victim_id(999);
                     m.label(msg::LABEL_REAL);
                     label_->write(m);
                   },
                   "no victim 999 in the registry"});
  table.push_back({"bad-alert", [&] {
                     msg::AlertCommand_ m;
                     m.command_id("bad-alert");
                     m.operator_id("opapi-test");
                     m.alert_id(123456);
                     m.action(msg::ALERT_ACKNOWLEDGE);
                     alert_->write(m);
                   },
                   "no alert 123456"});
  table.push_back({"", [&] {
                     auto m = with_header<msg::SelectRobot_>("");
                     select_->write(m);
                   },
                   "command_id is empty"});

  for (const auto& row : table) row.send();
  for (const auto& row : table) {
    auto rep = reply(row.id);
    ASSERT_TRUE(rep) << "no reply to '" << row.id << "'\n" << bridge_->output();
    EXPECT_EQ(rep->status(), msg::REPLY_REJECTED) << row.id;
    EXPECT_NE(rep->reason().find(row.reason), std::string::npos) << row.id << ": " << rep->reason();
  }
  // A command id is an idempotency key (docs/operator-api.md, "Command ids"): the same command
  // sent again gets its first verdict replayed, never a second execution; another command under
  // that id is refused.
  auto sel = with_header<msg::SelectRobot_>("select-1");
  select_->write(sel);
  ASSERT_TRUE(reply("select-1"));
  select_->write(sel);
  ASSERT_TRUE(wait_until([&] { return reply_count("select-1") == 2; }, kEventDeadline));
  select_->write(with_header<msg::SelectRobot_>("select-1", "robot_2"));
  ASSERT_TRUE(wait_until([&] { return reply_count("select-1") == 3; }, kEventDeadline));

  // Nothing more comes: a command for robot_3 (no controller here: the bridge holds it, as it has
  // no status from robot_3, docs/operator-api.md "After a controller starts") gets its one reply
  // when the bridge expires it, 1 s after, saying it was never sent; by then anything forwarded earlier was answered or
  // expired too, and its reply went out before (one writer, in order).
  auto expire = with_header<msg::ModeCommand_>("expire-1", "robot_3");
  expire.action(msg::MODE_ACTION_SET_WEIGHT);
  expire.autonomy_weight(0.5);
  mode_->write(expire);
  const auto expired = reply("expire-1");
  ASSERT_TRUE(expired) << bridge_->output();
  EXPECT_NE(expired->reason().find("robot_3's controller is not reachable yet (no status from it)"), std::string::npos)
      << expired->reason();
  for (const auto& row : table) EXPECT_EQ(reply_count(row.id), 1u) << "exactly one reply for '" << row.id << "'";
  {
    int accepted = 0, replayed = 0, rejected = 0;
    for (const auto& x : replies_->get()) {
      if (x.command_id() != "select-1") continue;
      const bool replay = x.reason().rfind("replay: ", 0) == 0;
      if (x.status() == msg::REPLY_ACCEPTED) {
        ++(replay ? replayed : accepted);
      } else {
        ++rejected;
        EXPECT_NE(x.reason().find("it names another command"), std::string::npos) << x.reason();
      }
    }
    EXPECT_EQ(accepted, 1);
    EXPECT_EQ(replayed, 1) << "the same command again: its verdict replayed";
    EXPECT_EQ(rejected, 1) << "another command under the same id";
  }
  const auto after = truth_->get("robot_1").pose();
  EXPECT_LT(std::hypot(after.x() - rest.x(), after.y() - rest.y()), 0.02) << "a rejected command moved the robot";
  EXPECT_TRUE(bridge_->alive()) << bridge_->output();
  EXPECT_TRUE(controller_->alive()) << controller_->output();
  const auto tick = status_->get("robot_1").tick();
  EXPECT_TRUE(wait_until([&] { return status_->get("robot_1").tick() > tick + 5; }, kEventDeadline))
      << "robot_1 stopped ticking";
}

// The intervention service retires an alert past its resolved history by unregistering it
// (readers see it disposed); the bridge then forgets it, or it would keep every alert of a
// mission (the soak found its RSS growing with them, docs/reliability.md). Control: before the
// retirement the bridge knows the alert (its refusal says "already resolved").
TEST_F(OperatorApiTest, AnAlertTheInterventionServiceRetiresIsForgottenByTheBridge) {
  dds::Writer<msg::Alert_PubSubType> alerts(*p_, dds::topic::kAlerts);
  ASSERT_TRUE(wait_until([&] { return alerts.matched() > 0; }, kEventDeadline)) << bridge_->output();
  msg::Alert_ a;
  a.alert_id(4242);
  a.robot_id("robot_1");
  a.state(msg::ALERT_RESOLVED);
  ASSERT_TRUE(alerts.write(a));
  msg::AlertCommand_ ack;
  ack.operator_id("opapi-test");
  ack.alert_id(4242);
  ack.action(msg::ALERT_ACKNOWLEDGE);
  ASSERT_TRUE(replies_with(*alert_, ack, "alert 4242 is already resolved")) << bridge_->output();
  ASSERT_TRUE(alerts.unregister(a));
  EXPECT_TRUE(replies_with(*alert_, ack, "no alert 4242")) << bridge_->output();
}

}  // namespace
}  // namespace usar
