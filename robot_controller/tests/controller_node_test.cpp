// The controller node over DDS, in a real process (usar_controller hosting two
// robots) on this test's domain. The test plays the simulation (sensor frames,
// the world's extent) and the HMI bridge (validated operator commands), and
// checks what the node publishes: one command per tick, exactly one reply per
// command, status, map updates, behaviour sets, stale-sensor stops.
#include <gtest/gtest.h>
#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <map>
#include <mutex>
#include <set>
#include <thread>

#include "common/dds/candidates_batch.h"
#include "common/dds/cdr.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/dds/perception_convert.h"
#include "system/profile/profile.h"
#include "tests/support/observer.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using testing::acknowledged;
using testing::All;
using testing::kEventDeadline;
using testing::Latest;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

// Every sample of a stream up to 64 per instance (as the controller writes them in a burst).
constexpr int kKeep64 = 64;

/// How often `what` occurs in `text`.
std::size_t occurrences(const std::string& text, const std::string& what) {
  std::size_t n = 0;
  for (auto at = text.find(what); at != std::string::npos; at = text.find(what, at + what.size())) ++n;
  return n;
}

class ControllerNodeTest : public ::testing::Test {
 protected:
  explicit ControllerNodeTest(std::string profile = "default", std::vector<std::string> sets = {})
      : profile_name_(std::move(profile)),
        sets_(std::move(sets)),
        profile_(load_profile(profile_name_)),
        dds_(profile_.dds, profile_.qos, profile_.time_scale(), "controller_node_test"),
        frames_(dds_, dds::topic::kSensors),
        world_(dds_, dds::topic::kWorldInfo),
        estop_(dds_, dds::topic::kRobotEstop),
        joystick_(dds_, dds::topic::kRobotJoystick),
        waypoints_(dds_, dds::topic::kRobotWaypoints),
        behaviour_(dds_, dds::topic::kRobotBehaviour),
        mode_(dds_, dds::topic::kRobotMode),
        cmds_(dds_, dds::topic::kCmdVel, kKeep64),
        replies_(dds_, dds::topic::kRobotReplies, kKeep64),
        maps_(dds_, dds::topic::kMapUpdates, kKeep64),
        status_(dds_, dds::topic::kStatus, [](const msg::RobotStatus_& s) { return s.robot_id(); }),
        behaviours_(dds_, dds::topic::kBehaviours, [](const msg::BehaviourSet_& b) { return b.robot_id(); }) {}

  void SetUp() override {
    msg::WorldInfo_ w;
    w.name("test arena");
    w.width(10.0);
    w.height(8.0);
    world_.write(w);  // durable: the controller gets it whenever it joins
    std::vector<std::string> args{"--profile", profile_name_, "--robots", "robot_1,robot_2"};
    for (const auto& kv : sets_) args.insert(args.end(), {"--set", kv});
    controller_ = std::make_unique<Process>(
        std::string("node_test_controller_") + ::testing::UnitTest::GetInstance()->current_test_info()->name(),
        "usar_controller", args);
    ASSERT_TRUE(wait_until([&] { return cmds_.matched() > 0 && replies_.matched() > 0 && mode_.matched() > 0 &&
                                        joystick_.matched() > 0 && estop_.matched() > 0 && frames_.matched() > 0 &&
                                        world_.matched() > 0 && behaviour_.matched() > 0 && waypoints_.matched() > 0; },
                           kEventDeadline))
        << controller_->output();
    // The arena is in the controller's reader before the first frame (its map covers it; in
    // lockstep a first frame is not held back for it). Real-time frames are best effort: the
    // tests that send them pump at 10 Hz and wait for what the controller publishes, so a
    // first frame lost while its reader still matches our writer costs nothing.
    ASSERT_TRUE(acknowledged(world_)) << controller_->output();
    // Its replies reach this reader (its reply writer matches it on its own schedule).
    probe();
  }
  void TearDown() override {
    stop_pump();
    if (controller_) {
      EXPECT_EQ(controller_->stop(), 0) << controller_->output();
    }
  }

  // A sensor frame: nothing in range, the robot at (5, 4) facing +x; with `victims`, an ambiguous
  // blob (a victim beyond the identification range) in view, and a real one at 0.8 m from tick 4.
  void send_frame(const std::string& robot, Tick tick, bool victims = false) {
    Perception p;
    p.tick = tick;
    p.stamp = SimTime::from_ms(static_cast<std::int64_t>(tick) * 100);
    p.pose = {5.0, 4.0, 0.0};
    p.laser.angle_min = -kPi / 2;
    p.laser.angle_increment = kPi / 360;
    p.laser.range_max = 8.0;
    p.laser.ranges.assign(361, std::numeric_limits<float>::infinity());
    for (std::size_t i = 0; i < 361; ++i)
      if (std::abs(p.laser.bearing(i)) < 0.3) p.laser.ranges[i] = static_cast<float>(5.0 / std::cos(p.laser.bearing(i)));
    if (victims) {
      p.blobs.push_back({BlobColour::kAmbiguous, 0.4, 3.0, 0.1, 0.1});
      if (tick >= 4) p.blobs.push_back({BlobColour::kGreen, -0.2, 0.8, 0.2, 0.2});
    }
    msg::SensorFrame_ f;
    dds::fill_frame(robot, p, f);
    frames_.write(f);
  }
  // Frames for both robots at 10 Hz, as the sim in real time.
  void start_pump(bool victims = false) {
    pumping_ = true;
    pump_ = std::thread([this, victims] {
      while (pumping_) {
        const Tick t = ++tick_;
        send_frame("robot_1", t, victims);
        send_frame("robot_2", t, victims);
        std::this_thread::sleep_for(100ms);
      }
    });
  }
  void stop_pump() {
    pumping_ = false;
    if (pump_.joinable()) pump_.join();
  }
  // A command the controller refuses without changing anything (robot_1's autonomy weight 2),
  // sent once the one before was answered, and its reply: the control loop passed one of its
  // command drain points after the command arrived. Those come after every frame it handles and
  // at the start of every pass, and a pass ends only once no frame is left in its reader.
  msg::CommandReply_ probe() {
    msg::ModeCommand_ m;
    m.operator_id("probe");
    m.robot_id("robot_1");
    m.action(msg::MODE_ACTION_SET_WEIGHT);
    m.autonomy_weight(2.0);
    const auto r = testing::request(replies_, [&](const std::string& id) {
      m.command_id(id);
      mode_.write(m);
    });
    EXPECT_TRUE(r) << "no reply to a probe\n" << logs();
    return r.value_or(msg::CommandReply_{});
  }
  // Reliable (lockstep) frames: the controller's loop has handled (answered or held) the
  // `frames` frames written since it last handled one, and then ended a pass (where held first
  // ticks are answered): the frames are in its reader (acknowledged), and between the drain
  // points of two probes sent after that lies a frame handled or the end of a pass, so frames + 2
  // probes pass every frame and a pass end.
  void await_handled(std::size_t frames) {
    ASSERT_TRUE(acknowledged(frames_)) << logs();
    for (std::size_t i = 0; i < frames + 2; ++i) probe();
  }
  std::size_t replies_to(const std::string& id) const {
    return replies_.count([&](const msg::CommandReply_& r) { return r.command_id() == id; });
  }
  msg::CommandReply_ reply(const std::string& id, const std::string& robot = "robot_1") const {
    for (const auto& r : replies_.get())
      if (r.command_id() == id && r.robot_id() == robot) return r;
    return {};
  }
  std::string logs() const { return controller_ ? controller_->output() : ""; }

  std::string profile_name_;
  std::vector<std::string> sets_;  ///< --set overrides for the controller
  Profile profile_;
  dds::Participant dds_;
  dds::Writer<msg::SensorFrame_PubSubType> frames_;
  dds::Writer<msg::WorldInfo_PubSubType> world_;
  dds::Writer<msg::EmergencyStop_PubSubType> estop_;
  dds::Writer<msg::JoystickCommand_PubSubType> joystick_;
  dds::Writer<msg::WaypointCommand_PubSubType> waypoints_;
  dds::Writer<msg::BehaviourCommand_PubSubType> behaviour_;
  dds::Writer<msg::ModeCommand_PubSubType> mode_;
  All<msg::VelocityCommand_PubSubType> cmds_;
  All<msg::CommandReply_PubSubType> replies_;
  All<msg::MapUpdate_PubSubType> maps_;
  Latest<msg::RobotStatus_PubSubType> status_;
  Latest<msg::BehaviourSet_PubSubType> behaviours_;
  std::unique_ptr<Process> controller_;
  std::atomic<bool> pumping_{false};
  std::atomic<Tick> tick_{0};
  std::thread pump_;
};

// Lockstep (reliable sensor frames, as the lockstep profile has them): every tick answered exactly once.
class LockstepNodeTest : public ControllerNodeTest {
 protected:
  LockstepNodeTest() : ControllerNodeTest("lockstep") {}
};

TEST_F(LockstepNodeTest, AnswersEachTickOnceAndRepeatsTheCachedCommandForARepeatedTick) {
  auto for_tick = [&](const char* robot, Tick t) {
    return cmds_.count([&](const msg::VelocityCommand_& c) { return c.robot_id() == robot && c.tick() == t; });
  };
  // Not hosted here: never answered. Sent first, so the five ticks answered below come after it.
  send_frame("robot_3", 1);
  // Each tick once the one before was answered (the lockstep sensor reader keeps one frame per
  // robot, as the sim sends them).
  for (Tick t = 1; t <= 5; ++t) {
    send_frame("robot_1", t);
    ASSERT_TRUE(wait_until([&] { return for_tick("robot_1", t) >= 1; }, kEventDeadline)) << t << "\n" << logs();
  }
  for (Tick t = 1; t <= 5; ++t) EXPECT_EQ(for_tick("robot_1", t), 1u) << t;
  send_frame("robot_1", 5);  // the same tick again (lockstep start-up)
  ASSERT_TRUE(wait_until([&] { return for_tick("robot_1", 5) == 2; }, kEventDeadline));
  std::vector<msg::VelocityCommand_> fives;
  for (const auto& c : cmds_.get())
    if (c.robot_id() == "robot_1" && c.tick() == 5) fives.push_back(c);
  ASSERT_EQ(fives.size(), 2u);
  EXPECT_EQ(fives[0].linear(), fives[1].linear());
  EXPECT_EQ(fives[0].angular(), fives[1].angular());
  EXPECT_GT(fives[0].linear(), 0.0);  // the default mode drives the explore behaviour
  EXPECT_EQ(for_tick("robot_3", 1), 0u);
  // The status is there, with the fields the console and the intervention service read.
  ASSERT_TRUE(wait_until([&] { return status_.get("robot_1").tick() == 5; }, kEventDeadline));
  const auto s = status_.get("robot_1");
  EXPECT_EQ(s.mode(), msg::MODE_WEIGHTED);
  EXPECT_EQ(s.behaviour(), "explore");
  EXPECT_EQ(s.fsm_state(), "explore");
  EXPECT_EQ(s.schemas().size(), 4u);
  EXPECT_TRUE(s.has_goal());
  EXPECT_EQ(s.goal_kind(), "frontier");
  EXPECT_EQ(s.operator_input_age(), -1.0);
  EXPECT_TRUE(s.stop_reason().empty());
}

// The test plays the bridge's registry: in lockstep a tick's registry entries (decided 10 ticks
// earlier) apply only once the bridge's progress covers them and its records have arrived.
TEST_F(LockstepNodeTest, WaitsForTheBridgesRegistryDecisionsBeforeATick) {
  dds::Writer<msg::RegistryProgress_PubSubType> progress(dds_, dds::topic::kRegistryProgress);
  dds::Writer<msg::VictimRecord_PubSubType> registry(dds_, dds::topic::kVictimRegistry);
  ASSERT_TRUE(wait_until([&] { return progress.matched() > 0 && registry.matched() > 0; }, kEventDeadline)) << logs();
  auto answered = [&](Tick t) {
    return cmds_.count([&](const msg::VelocityCommand_& c) { return c.robot_id() == "robot_1" && c.tick() == t; }) > 0;
  };
  // The report is in the controller's reader before the next frame.
  auto report = [&](Tick through, std::uint64_t sequence) {
    msg::RegistryProgress_ pr;
    pr.decided_through(through);
    pr.registry_sequence(sequence);
    ASSERT_TRUE(progress.write(pr));
    ASSERT_TRUE(acknowledged(progress)) << logs();
  };
  // A tick waits for the bridge at most 0.25 s (docs/controller.md, "The registry in lockstep")
  // and publishes nothing while it waits, so only time shows the hold; the requirement is that
  // time, and the test looks inside it: the frame in the controller's reader (acknowledged, at
  // most one 50-ms heartbeat period after it arrived), 100 ms without an answer, then what the
  // tick waits for. That leaves the release about 100 ms; had it come too late the tick would go
  // on its timeout, which the log would say (checked below).
  auto held = [&](Tick t) {
    if (!acknowledged(frames_)) return false;
    std::this_thread::sleep_for(100ms);
    return !answered(t);
  };
  // Until the bridge has reported once there is nothing to wait for (it may not have every
  // robot's candidates yet).
  for (Tick t = 1; t <= 10; ++t) send_frame("robot_1", t);
  ASSERT_TRUE(wait_until([&] { return answered(10); }, kEventDeadline)) << logs();
  report(0, 0);
  send_frame("robot_1", 11);  // due: what was decided by tick 1, which the bridge has not reached
  EXPECT_TRUE(held(11)) << "answered before the bridge's decisions for tick 1 were known";
  report(5, 0);
  for (Tick t = 12; t <= 15; ++t) send_frame("robot_1", t);
  ASSERT_TRUE(wait_until([&] { return answered(15); }, kEventDeadline)) << logs();
  // The progress overtakes the record it covers (another writer): the tick waits for the record.
  report(6, 1);  // the registry writer's first record, not written yet
  send_frame("robot_1", 16);
  EXPECT_TRUE(held(16)) << "answered although a record the bridge decided by tick 6 had not arrived";
  msg::VictimRecord_ v;
  v.victim_id(1);
  v.label(msg::LABEL_REAL);
  v.labelled_at(dds::to_msg(SimTime::from_ms(600)));  // decided at tick 6: due at 16
  ASSERT_EQ(registry.write_sequenced(v), 1u);
  ASSERT_TRUE(wait_until([&] { return answered(16); }, kEventDeadline)) << logs();
  // The log is the interface here: each registry wait that times out is reported there as making
  // the run not reproducible (docs/controller.md), and nowhere else.
  EXPECT_EQ(logs().find("not reproducible"), std::string::npos) << "every tick so far went through the gate, none timed out\n"
                                                               << logs();
  // A bridge that stops deciding holds each tick back a moment, says so, and after a while is
  // not waited for any more: the run goes on at full speed.
  for (Tick t = 17; t <= 40; ++t) {
    send_frame("robot_1", t);
    ASSERT_TRUE(wait_until([&] { return answered(t); }, kEventDeadline)) << t << "\n" << logs();
  }
  const std::string gave_up = "no longer waiting for them; this run is not reproducible tick for tick";
  EXPECT_NE(logs().find(gave_up), std::string::npos) << logs();
  // Not waiting any more: a tick that waited again would time out again (the bridge still
  // decides nothing) and, past the give-up, say so again; the give-up stays the only one.
  for (Tick t = 41; t <= 45; ++t) {
    send_frame("robot_1", t);
    ASSERT_TRUE(wait_until([&] { return answered(t); }, kEventDeadline)) << t << "\n" << logs();
  }
  EXPECT_EQ(occurrences(logs(), gave_up), 1u) << "still waiting after giving up\n" << logs();
}

// Lockstep with a bridge expected (the trials set this): the first tick is held back until the
// bridge is there (its registry progress writer, created after its candidates reader, matched),
// and the candidates are durable, so the bridge gets every robot's candidates from the first
// tick on. Before this, a bridge that came up a few ticks into the run never had some robots'
// first candidates, its registry decisions lagged, and that run differed from the others.
class LockstepBridgeStartTest : public ControllerNodeTest {
 protected:
  explicit LockstepBridgeStartTest(const char* candidates = "per_robot")
      : ControllerNodeTest("lockstep", {"controller.publish.lockstep_wait_for_bridge=true",
                                        std::string("controller.publish.candidates=") + candidates}) {}
  std::size_t answered(const std::string& robot, Tick t) const {
    return cmds_.count([&](const msg::VelocityCommand_& c) { return c.robot_id() == robot && c.tick() == t; });
  }
};

TEST_F(LockstepBridgeStartTest, HoldsTheFirstTickUntilTheBridgeIsThereAndItGetsTheFirstCandidates) {
  // Another reader of the candidates (the intervention service has one) does not count.
  All<msg::VictimCandidates_PubSubType> other(dds_, dds::topic::kVictimCandidates, kKeep64);
  send_frame("robot_1", 0);
  send_frame("robot_2", 0);
  await_handled(2);  // the loop took both frames, and ended a pass since: they were held
  EXPECT_EQ(answered("robot_1", 0), 0u) << "answered before the bridge was there\n" << logs();
  EXPECT_EQ(answered("robot_2", 0), 0u);
  // The bridge comes up as the real one does: its (durable, lockstep) candidates reader, then its
  // progress writer. The held frames are answered now, without the sim sending them again.
  All<msg::VictimCandidates_PubSubType> candidates(dds_, dds::topic::kVictimCandidates, kKeep64, /*durable=*/true);
  dds::Writer<msg::RegistryProgress_PubSubType> progress(dds_, dds::topic::kRegistryProgress);
  ASSERT_TRUE(wait_until([&] { return answered("robot_1", 0) == 1 && answered("robot_2", 0) == 1; }, kEventDeadline))
      << logs();
  auto candidates_at = [&](const std::string& robot, Tick t) {
    return candidates.count([&](const msg::VictimCandidates_& c) { return c.robot_id() == robot && c.tick() == t; });
  };
  ASSERT_TRUE(wait_until([&] { return candidates_at("robot_1", 0) == 1 && candidates_at("robot_2", 0) == 1; },
                         kEventDeadline))
      << "the first tick's candidates did not reach the reader that was waited for\n" << logs();
  send_frame("robot_1", 1);  // from then on, ticks go through at once
  ASSERT_TRUE(wait_until([&] { return answered("robot_1", 1) == 1; }, kEventDeadline)) << logs();
  // The log is the interface: a start without the bridge is reported there only (docs/configuration.md,
  // publish.lockstep_wait_for_bridge), as is every tick that did not go through the registry gate.
  EXPECT_EQ(logs().find("not reproducible"), std::string::npos) << logs();
}

// The same with the candidates batched (the lockstep profile's controller.publish.candidates): the
// bridge's batch reader is the one waited for, and it gets both robots' first lists, each in a batch.
class LockstepBridgeStartBatchTest : public LockstepBridgeStartTest {
 protected:
  LockstepBridgeStartBatchTest() : LockstepBridgeStartTest("batch") {}
};

TEST_F(LockstepBridgeStartBatchTest, HoldsTheFirstTickUntilTheBridgeIsThereAndItGetsTheFirstBatches) {
  All<msg::VictimCandidatesBatch_PubSubType> other(dds_, dds::topic::kVictimCandidatesBatch, kKeep64);
  send_frame("robot_1", 0);
  send_frame("robot_2", 0);
  await_handled(2);
  EXPECT_EQ(answered("robot_1", 0), 0u) << "answered before the bridge was there\n" << logs();
  EXPECT_EQ(answered("robot_2", 0), 0u);
  All<msg::VictimCandidatesBatch_PubSubType> batches(dds_, dds::topic::kVictimCandidatesBatch, kKeep64,
                                                     /*durable=*/true);
  dds::Writer<msg::RegistryProgress_PubSubType> progress(dds_, dds::topic::kRegistryProgress);
  ASSERT_TRUE(wait_until([&] { return answered("robot_1", 0) == 1 && answered("robot_2", 0) == 1; }, kEventDeadline))
      << logs();
  auto lists_at = [&](const std::string& robot, Tick t) {
    std::size_t n = 0;
    for (const auto& b : batches.get())
      dds::for_each_robot(b, [&](const msg::VictimCandidates_& c) { n += c.robot_id() == robot && c.tick() == t; });
    return n;
  };
  ASSERT_TRUE(wait_until([&] { return lists_at("robot_1", 0) == 1 && lists_at("robot_2", 0) == 1; }, kEventDeadline))
      << "the first tick's candidates did not reach the batch reader that was waited for\n" << logs();
  // Batch only: the process has no per-robot candidates writer. The control case is a reader of
  // its status made at the same moment: once the controller's status writer matched that one, it
  // has seen both readers.
  All<msg::VictimCandidates_PubSubType> singles(dds_, dds::topic::kVictimCandidates, kKeep64, /*durable=*/true);
  All<msg::RobotStatus_PubSubType> statuses(dds_, dds::topic::kStatus);
  ASSERT_TRUE(wait_until([&] { return statuses.matched() > 0; }, kEventDeadline)) << logs();
  EXPECT_EQ(singles.matched(), 0) << "a per-robot candidates writer matched with publish.candidates batch";
  EXPECT_EQ(logs().find("not reproducible"), std::string::npos) << logs();
}

// The requirement is a time: the first tick waits for the bridge at most 10 s (kLockstepStartWaitS).
// The lower bound holds on any machine (load only lengthens the wait); the upper one, 20 s, leaves
// the start 10 s beyond its own.
TEST_F(LockstepBridgeStartTest, ABridgeThatNeverComesHoldsTheFirstTickBoundedAndIsReported) {
  const auto before = std::chrono::steady_clock::now();
  send_frame("robot_1", 0);
  ASSERT_TRUE(wait_until([&] { return answered("robot_1", 0) == 1; }, 20s)) << logs();
  EXPECT_GT(std::chrono::steady_clock::now() - before, 9s) << "did not wait for the bridge";
  // The log is the interface: the start without a bridge is reported there (docs/configuration.md).
  EXPECT_NE(logs().find("lockstep start: no bridge (registry progress writer) after 10 s"), std::string::npos) << logs();
  EXPECT_NE(logs().find("this run is not reproducible tick for tick"), std::string::npos) << logs();
}

TEST_F(LockstepNodeTest, ATickGoingBackIsANewRunAndTheRobotStartsAfresh) {
  for (Tick t = 1; t <= 3; ++t) send_frame("robot_1", t);
  ASSERT_TRUE(wait_until([&] { return status_.get("robot_1").tick() == 3; }, kEventDeadline)) << logs();
  ASSERT_TRUE(wait_until([&] { return behaviours_.has("robot_1"); }, kEventDeadline)) << "published at start";
  const auto sets_before = behaviours_.count("robot_1");
  msg::ModeCommand_ m;
  m.command_id("m1");
  m.operator_id("alice");
  m.robot_id("robot_1");
  m.action(msg::MODE_ACTION_SET_MODE);
  m.mode(msg::MODE_TELEOPERATED);
  mode_.write(m);
  ASSERT_TRUE(wait_until([&] { return replies_to("m1") == 1; }, kEventDeadline));
  send_frame("robot_1", 4);
  ASSERT_TRUE(wait_until([&] { return status_.get("robot_1").mode() == msg::MODE_TELEOPERATED; }, kEventDeadline));
  send_frame("robot_1", 1);  // the simulation restarted
  ASSERT_TRUE(wait_until([&] { return status_.get("robot_1").tick() == 1; }, kEventDeadline)) << logs();
  EXPECT_EQ(status_.get("robot_1").mode(), msg::MODE_WEIGHTED);  // the profile's mode again
  EXPECT_EQ(status_.get("robot_1").operator_input_age(), -1.0);
  // A new run, said in samples: the fresh controller publishes its behaviours again (the
  // profile's, as at start) before it answers the tick.
  EXPECT_TRUE(wait_until([&] { return behaviours_.count("robot_1") == sets_before + 1; }, kEventDeadline)) << logs();
  EXPECT_EQ(behaviours_.get("robot_1").active(), "explore");
}

TEST_F(ControllerNodeTest, EveryCommandGetsExactlyOneReplyAcceptedOrRefusedWithAReason) {
  start_pump();
  ASSERT_TRUE(wait_until([&] { return status_.has("robot_1") && status_.has("robot_2"); }, kEventDeadline)) << logs();
  msg::ModeCommand_ weight;
  weight.command_id("w1");
  weight.operator_id("alice");
  weight.robot_id("robot_1");
  weight.action(msg::MODE_ACTION_SET_WEIGHT);
  weight.autonomy_weight(1.5);
  mode_.write(weight);
  msg::ModeCommand_ teleop = weight;
  teleop.command_id("m1");
  teleop.action(msg::MODE_ACTION_SET_MODE);
  teleop.mode(msg::MODE_TELEOPERATED);
  mode_.write(teleop);
  msg::JoystickCommand_ nan_stick;
  nan_stick.command_id("j1");
  nan_stick.operator_id("alice");
  nan_stick.robot_id("robot_1");
  nan_stick.forward(std::nan(""));
  joystick_.write(nan_stick);
  msg::BehaviourCommand_ save;
  save.command_id("b1");
  save.operator_id("alice");
  save.robot_id("robot_2");
  save.action(msg::BEHAVIOUR_SAVE);
  behaviour_.write(save);
  msg::BehaviourCommand_ load = save;
  load.command_id("b2");
  load.action(msg::BEHAVIOUR_LOAD);
  load.document("active: explore\nbehaviours: {explore: {schemas: {x: {type: warp}}}}\n");
  behaviour_.write(load);
  msg::WaypointCommand_ wp;
  wp.command_id("p1");
  wp.operator_id("alice");
  wp.robot_id("robot_1");
  wp.action(msg::WAYPOINT_ADD);
  msg::Point2D_ a;
  a.x(6.0);
  a.y(4.0);
  wp.points().push_back(a);
  waypoints_.write(wp);
  msg::WaypointCommand_ elsewhere = wp;
  elsewhere.command_id("p2");
  elsewhere.robot_id("robot_9");  // hosted by nobody here: no reply from this process
  waypoints_.write(elsewhere);
  msg::EmergencyStop_ all;
  all.command_id("e1");
  all.operator_id("bob");
  all.robot_id("*");
  all.action(msg::STOP_ENGAGE);
  estop_.write(all);

  ASSERT_TRUE(wait_until([&] { return replies_to("e1") == 2 && replies_to("p1") == 1 && replies_to("b2") == 1; },
                         kEventDeadline))
      << logs();
  // Nothing more may come: two probes later (the first drained with or after the commands above,
  // the second after that whole drain of the five command readers), every command was taken.
  probe();
  probe();
  for (const char* id : {"w1", "m1", "j1", "b1", "b2", "p1"}) EXPECT_EQ(replies_to(id), 1u) << id;
  EXPECT_EQ(replies_to("e1"), 2u);  // one per hosted robot
  EXPECT_EQ(replies_to("p2"), 0u);

  const auto w1 = reply("w1");
  EXPECT_EQ(w1.status(), msg::REPLY_REJECTED);
  EXPECT_NE(w1.reason().find("autonomy weight = 1.5 is out of range (allowed: 0 .. 1)"), std::string::npos);
  EXPECT_EQ(w1.operator_id(), "alice");
  EXPECT_EQ(w1.command_kind(), "mode");
  EXPECT_EQ(reply("m1").status(), msg::REPLY_ACCEPTED);
  EXPECT_EQ(reply("j1").status(), msg::REPLY_REJECTED);
  EXPECT_NE(reply("j1").reason().find("not a finite number"), std::string::npos);
  const auto b1 = reply("b1", "robot_2");
  EXPECT_EQ(b1.status(), msg::REPLY_ACCEPTED);
  EXPECT_NE(b1.detail().find("active: explore"), std::string::npos) << b1.detail();
  EXPECT_NE(b1.detail().find("avoid_static_obstacles"), std::string::npos);
  const auto b2 = reply("b2", "robot_2");
  EXPECT_EQ(b2.status(), msg::REPLY_REJECTED);
  EXPECT_NE(b2.reason().find("unknown schema type 'warp'"), std::string::npos) << b2.reason();
  EXPECT_EQ(reply("p1").status(), msg::REPLY_ACCEPTED);
  EXPECT_EQ(reply("e1", "robot_2").status(), msg::REPLY_ACCEPTED);

  // The status shows what the commands did; the emergency stop holds both robots.
  ASSERT_TRUE(wait_until([&] { return status_.get("robot_1").emergency_stop() && status_.get("robot_2").emergency_stop(); },
                         kEventDeadline));
  const auto s = status_.get("robot_1");
  EXPECT_EQ(s.mode(), msg::MODE_TELEOPERATED);
  EXPECT_EQ(s.waypoints().size(), 1u);
  EXPECT_NE(s.stop_reason().find("emergency stop engaged by operator 'bob'"), std::string::npos) << s.stop_reason();
  EXPECT_EQ(s.linear(), 0.0);
  EXPECT_GE(s.operator_input_age(), 0.0);
  const Tick now = tick_;
  ASSERT_TRUE(wait_until([&] { return cmds_.count([&](const msg::VelocityCommand_& c) { return c.tick() > now; }) >= 2; },
                         kEventDeadline));
  for (const auto& c : cmds_.get())
    if (c.tick() > now) {
      EXPECT_EQ(c.linear(), 0.0);
      EXPECT_EQ(c.angular(), 0.0);
    }
}

TEST_F(ControllerNodeTest, StaleSensorFramesStopTheRobotWithAReason) {
  start_pump();
  ASSERT_TRUE(wait_until([&] { return status_.has("robot_1"); }, kEventDeadline)) << logs();
  stop_pump();
  ASSERT_TRUE(wait_until([&] { return status_.get("robot_1").stop_reason().find("sensor data stale") != std::string::npos; },
                         kEventDeadline))
      << logs();
  const auto s = status_.get("robot_1");
  EXPECT_EQ(s.linear(), 0.0);
  EXPECT_GE(s.sensor_age(), 0.3);
  // The stop reaches the simulation too: robot_1's newest command is a zero one for the last
  // tick it had (the status's), sent again while its frames stay away.
  auto newest_command = [&] {
    const auto all = cmds_.get();
    const auto it =
        std::find_if(all.rbegin(), all.rend(), [](const msg::VelocityCommand_& c) { return c.robot_id() == "robot_1"; });
    return it == all.rend() ? msg::VelocityCommand_{} : *it;
  };
  EXPECT_TRUE(wait_until([&] {
    const auto c = newest_command();
    return c.tick() == s.tick() && c.linear() == 0.0 && c.angular() == 0.0;
  }, kEventDeadline)) << "tick " << newest_command().tick() << ", linear " << newest_command().linear() << "\n" << logs();
  // Frames again: moving again, no stop reason.
  start_pump();
  ASSERT_TRUE(wait_until([&] { return status_.get("robot_1").stop_reason().empty(); }, kEventDeadline)) << logs();
}

TEST_F(ControllerNodeTest, PublishesItsBehavioursDurablyAndItsMapFromTheAnnouncedArena) {
  ASSERT_TRUE(wait_until([&] { return behaviours_.has("robot_1") && behaviours_.has("robot_2"); }, kEventDeadline)) << logs();
  const auto b = behaviours_.get("robot_1");
  EXPECT_EQ(b.active(), "explore");
  ASSERT_EQ(b.behaviours().size(), 2u);
  ASSERT_EQ(b.schema_types().size(), 4u);
  EXPECT_EQ(b.schema_types()[0].params()[0].name(), "gain");
  const auto revision = b.revision();
  start_pump();
  msg::BehaviourCommand_ gain;
  gain.command_id("g1");
  gain.operator_id("alice");
  gain.robot_id("robot_1");
  gain.action(msg::BEHAVIOUR_SET_PARAM);
  gain.behaviour("explore");
  gain.schema("noise");
  gain.param("gain");
  gain.value(3.0);
  behaviour_.write(gain);
  ASSERT_TRUE(wait_until([&] { return behaviours_.get("robot_1").revision() == revision + 1; }, kEventDeadline)) << logs();
  EXPECT_EQ(reply("g1").status(), msg::REPLY_ACCEPTED);
  // A late joiner gets the latest set (transient local).
  dds::Participant late(profile_.dds, profile_.qos, profile_.time_scale(), "late_joiner");
  Latest<msg::BehaviourSet_PubSubType> late_sets(late, dds::topic::kBehaviours,
                                                 [](const msg::BehaviourSet_& x) { return x.robot_id(); });
  ASSERT_TRUE(wait_until([&] { return late_sets.get("robot_1").revision() == revision + 1; }, kEventDeadline));
  // The map: a full snapshot first, then increments; the grid covers the announced 10 x 8 m arena plus the margin.
  ASSERT_TRUE(wait_until([&] { return maps_.count([](const auto& m) { return m.source() == "robot_1"; }) >= 3; },
                         kEventDeadline))
      << logs();
  std::vector<msg::MapUpdate_> mine;
  for (const auto& m : maps_.get())
    if (m.source() == "robot_1") mine.push_back(m);
  EXPECT_TRUE(mine.front().full_snapshot());
  EXPECT_EQ(mine.front().info().width(), 550u);  // (10 + 2 * 0.5) / 0.02
  EXPECT_EQ(mine.front().info().height(), 450u);
  EXPECT_NEAR(mine.front().info().origin_x(), -0.5, 1e-9);
  for (std::size_t i = 1; i < mine.size(); ++i) EXPECT_EQ(mine[i].seq(), mine[i - 1].seq() + 1);
  for (const auto& m : mine) {
    ASSERT_EQ(m.cells().size(), m.values().size());
    for (auto v : m.values()) EXPECT_TRUE(v >= -1 && v <= 21);
  }
}

}  // namespace
}  // namespace usar

namespace usar {
namespace {

// controller.publish.candidates both: every batch holds one tick, and its elements, decoded as a
// reader gets them (dds::for_each_robot), are byte for byte (CDR) the per-robot samples the
// process wrote for those robots at that tick, each (robot, tick) in exactly one batch, in the
// order the per-robot samples came; with victims in view, so the lists are not empty.
class CandidatesBatchNodeTest : public ControllerNodeTest {
 protected:
  CandidatesBatchNodeTest() : ControllerNodeTest("default", {"controller.publish.candidates=both"}) {}
};

TEST_F(CandidatesBatchNodeTest, EachBatchDecodesToThePerRobotSamplesOfItsTick) {
  All<msg::VictimCandidates_PubSubType> per_robot(dds_, dds::topic::kVictimCandidates, kKeep64);
  All<msg::VictimCandidatesBatch_PubSubType> batches(dds_, dds::topic::kVictimCandidatesBatch, kKeep64);
  ASSERT_TRUE(wait_until([&] { return per_robot.matched() > 0 && batches.matched() > 0; }, kEventDeadline)) << logs();
  start_pump(/*victims=*/true);
  // 20 ticks of both robots in the batches, with a non-empty list among them.
  auto lists = [&] {
    std::vector<msg::VictimCandidates_> out;
    for (const auto& b : batches.get()) dds::for_each_robot(b, [&](const msg::VictimCandidates_& c) { out.push_back(c); });
    return out;
  };
  ASSERT_TRUE(wait_until([&] { return lists().size() >= 40; }, kEventDeadline)) << logs();
  stop_pump();
  // What was written by then has arrived on both topics (reliable, the same writer process).
  const std::vector<msg::VictimCandidatesBatch_> bs = batches.get();
  ASSERT_TRUE(wait_until(
      [&] {
        std::size_t n = 0;
        for (const auto& b : bs) n += b.robots().size();
        return per_robot.size() >= n;
      },
      kEventDeadline));
  const std::vector<msg::VictimCandidates_> singles = per_robot.get();
  ASSERT_FALSE(singles.empty());
  // Each of our two readers matched the controller's writer on its own schedule (reliable,
  // volatile: a writer that has not yet matched a reader does not send it what it writes), so
  // one of them can have missed a first tick the other got. Compare from the first tick both
  // got, and require most of the run to be compared.
  Tick first_single = singles.front().tick(), first_batch = bs.front().tick();
  for (const auto& c : singles) first_single = std::min(first_single, c.tick());
  for (const auto& b : bs) first_batch = std::min(first_batch, b.tick());
  const Tick from = std::max(first_single, first_batch);
  std::map<std::pair<std::string, Tick>, std::string> single_cdr;  // (robot, tick) -> CDR of its sample
  std::map<std::string, std::vector<Tick>> single_order;
  for (const auto& c : singles) {
    if (c.tick() < from) continue;
    EXPECT_TRUE(single_cdr.emplace(std::make_pair(c.robot_id(), c.tick()), dds::to_cdr<msg::VictimCandidates_PubSubType>(c)).second)
        << c.robot_id() << " tick " << c.tick() << " written twice";
    single_order[c.robot_id()].push_back(c.tick());
  }
  std::set<std::pair<std::string, Tick>> in_batches;
  std::map<std::string, std::vector<Tick>> batch_order;
  std::size_t non_empty = 0;
  for (const auto& b : bs) {
    ASSERT_FALSE(b.robots().empty()) << "an empty batch was written";
    EXPECT_EQ(b.source(), "usar_controller:robot_1");
    // The batch through CDR and back, as a reader of the wire gets it.
    msg::VictimCandidatesBatch_ wire;
    ASSERT_TRUE(dds::from_cdr<msg::VictimCandidatesBatch_PubSubType>(dds::to_cdr<msg::VictimCandidatesBatch_PubSubType>(b), wire));
    dds::for_each_robot(wire, [&](const msg::VictimCandidates_& c) {
      EXPECT_EQ(c.tick(), b.tick()) << "a batch holds one tick";
      if (c.tick() < from) return;
      const auto key = std::make_pair(c.robot_id(), c.tick());
      EXPECT_TRUE(in_batches.insert(key).second) << c.robot_id() << " tick " << c.tick() << " in two batches";
      const auto it = single_cdr.find(key);
      ASSERT_NE(it, single_cdr.end()) << c.robot_id() << " tick " << c.tick() << " in a batch, not per robot";
      EXPECT_EQ(dds::to_cdr<msg::VictimCandidates_PubSubType>(c), it->second) << c.robot_id() << " tick " << c.tick();
      batch_order[c.robot_id()].push_back(c.tick());
      non_empty += c.candidates().empty() ? 0 : 1;
    });
  }
  EXPECT_GT(non_empty, 0u) << "no list had a candidate: the comparison saw only empty lists";
  // Every per-robot sample of the ticks the batches reached is in one, in the same order.
  for (const auto& [robot, ticks] : batch_order) {
    EXPECT_GE(ticks.size(), 15u) << robot << ": compared only from tick " << from << " (first per robot " << first_single
                                 << ", first batch " << first_batch << ")";
    const auto& all = single_order[robot];
    ASSERT_GE(all.size(), ticks.size()) << robot;
    EXPECT_EQ(std::vector<Tick>(all.begin(), all.begin() + static_cast<std::ptrdiff_t>(ticks.size())), ticks) << robot;
  }
  EXPECT_EQ(batch_order.size(), 2u);
}

}  // namespace
}  // namespace usar
