// usar_sim over DDS, in real processes on the test's own domain: a robot whose
// commands stop is safe-stopped within command_timeout_s of sim time and its
// SimRobotState_ says why (and the DDS deadline lapse is reported first); NaN
// and out-of-limit commands are refused or clamped and reported; the world is
// published once, durably, for late joiners; a sim that stalled does not stop robots whose
// commands answer every tick.
#include <gtest/gtest.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <signal.h>

#include <cmath>
#include <map>
#include <mutex>
#include <thread>
#include <vector>

#include "common/dds/cdr.h"
#include "common/dds/convert.h"
#include "system/profile/profile.h"
#include "sim_service/config/world_yaml.h"
#include "sim_service/core/generator.h"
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
using Clock = std::chrono::steady_clock;

/// Every SimRobotState_ sample of one robot, in arrival order, with its arrival time.
class StateLog {
 public:
  StateLog(dds::Participant& p, const std::string& robot) {
    dds::Reader<msg::SimRobotState_PubSubType>::Options o;
    o.keys = {robot};
    o.on_sample = [this](const msg::SimRobotState_& s, const auto&) {
      std::lock_guard<std::mutex> l(mutex_);
      samples_.push_back({s, Clock::now()});
    };
    reader_ = std::make_unique<dds::Reader<msg::SimRobotState_PubSubType>>(p, dds::topic::kSimRobotState, o);
  }
  struct Entry {
    msg::SimRobotState_ state;
    Clock::time_point arrived;
  };
  std::vector<Entry> all() const {
    std::lock_guard<std::mutex> l(mutex_);
    return samples_;
  }
  bool any(const std::function<bool(const msg::SimRobotState_&)>& pred) const {
    std::lock_guard<std::mutex> l(mutex_);
    for (const auto& e : samples_)
      if (pred(e.state)) return true;
    return false;
  }
  msg::SimRobotState_ last() const {
    std::lock_guard<std::mutex> l(mutex_);
    return samples_.empty() ? msg::SimRobotState_{} : samples_.back().state;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Entry> samples_;
  std::unique_ptr<dds::Reader<msg::SimRobotState_PubSubType>> reader_;
};

msg::VelocityCommand_ command(const std::string& robot, double linear, double angular, std::uint64_t tick) {
  msg::VelocityCommand_ c;
  c.robot_id(robot);
  c.tick(tick);
  c.linear(linear);
  c.angular(angular);
  return c;
}

class SimOverDds : public ::testing::Test {
 protected:
  void SetUp() override {
    profile_ = load_profile("default");
    participant_ = std::make_unique<dds::Participant>(profile_.dds, profile_.qos, profile_.time_scale(), "sim_dds_test");
  }
  Profile profile_;
  std::unique_ptr<dds::Participant> participant_;
};

TEST_F(SimOverDds, RobotWhoseCommandsStopIsSafeStoppedWithinTheTimeoutAndSaysWhy) {
  StateLog states(*participant_, "robot_1");
  dds::Writer<msg::VelocityCommand_PubSubType> commands(*participant_, dds::topic::kCmdVel);
  Process sim("sim_safe_stop", "usar_sim", {"--profile", "default"});
  ASSERT_TRUE(wait_until([&] { return !states.all().empty() && commands.matched() > 0; }, kEventDeadline)) << sim.output();
  EXPECT_NE(std::string(states.last().stop_reason()).find("no velocity command received yet"), std::string::npos);

  // Drive for 20 ticks (2 s of sim time), answering each tick the sim reports as a controller does.
  for (std::uint64_t t = states.last().tick(), until = t + 20; t < until; t = states.last().tick()) {
    commands.write(command("robot_1", 0.3, 0.0, t));
    ASSERT_TRUE(wait_until([&] { return states.last().tick() > t; }, kEventDeadline)) << sim.output();
  }
  ASSERT_TRUE(wait_until([&] { return std::abs(states.last().applied_linear() - 0.3) < 1e-9; }, kEventDeadline))
      << sim.output();
  EXPECT_FALSE(states.last().safe_stopped());
  const auto stopped_sending = Clock::now();

  // The commands stop: the DDS deadline lapse is reported, then the sim-time rule stops the robot.
  ASSERT_TRUE(wait_until([&] { return states.any([](const auto& s) { return s.safe_stopped(); }); }, kEventDeadline))
      << sim.output();
  const auto log = states.all();
  const msg::SimRobotState_* first_stop = nullptr;
  const StateLog::Entry* first_lapse = nullptr;
  for (const auto& e : log) {
    if (!first_lapse && e.state.deadline_misses() > 0) first_lapse = &e;
    if (!first_stop && e.state.safe_stopped()) first_stop = &e.state;
  }
  ASSERT_NE(first_stop, nullptr);
  const double timeout = profile_.sim.command_timeout_s, tick = profile_.sim.clock.tick_s;
  const double since_command = dds::from_msg(first_stop->stamp()).seconds() - dds::from_msg(first_stop->last_command_stamp()).seconds();
  EXPECT_GE(since_command, timeout - 1e-9) << "not before the timeout";
  EXPECT_LE(since_command, timeout + tick + 1e-9) << "the stop is decided at the first tick after command_timeout_s";
  EXPECT_NE(std::string(first_stop->stop_reason()).find("safe stop: no velocity command for"), std::string::npos)
      << first_stop->stop_reason();
  ASSERT_NE(first_lapse, nullptr) << "the command reader's deadline must be reported";
  // The requirement is a time: the command reader's DDS deadline (qos.command.deadline_s, 0.3 s
  // at 1x) lapses in real time; 1.5 s leaves the report 1.2 s for delivery on a loaded machine.
  EXPECT_LT(std::chrono::duration<double>(first_lapse->arrived - stopped_sending).count(), 1.5);
  // The robot brakes to a standstill.
  ASSERT_TRUE(wait_until([&] { return states.last().applied_linear() == 0.0; }, kEventDeadline));

  // A new command ends the safe stop.
  commands.write(command("robot_1", 0.2, 0.0, states.last().tick()));
  ASSERT_TRUE(wait_until([&] { return !states.last().safe_stopped() && states.last().commanded_linear() == 0.2; },
                         kEventDeadline));
  EXPECT_TRUE(std::string(states.last().stop_reason()).empty());
  EXPECT_EQ(sim.stop(), 0) << sim.output();
}

// A sim that was not scheduled for a while (a loaded host: run-queue waits of 0.5-0.7 s were
// measured here) continues from now: it does not run the missed ticks back to back, whose frames
// no controller could answer before the next step, so a robot whose commands answer every tick
// is not safe-stopped for the sim's own stall. Control: the same robot left unanswered is.
TEST_F(SimOverDds, AStalledSimDoesNotSafeStopARobotWhoseCommandsAnswerEveryTick) {
  StateLog states(*participant_, "robot_1");
  dds::Writer<msg::VelocityCommand_PubSubType> commands(*participant_, dds::topic::kCmdVel);
  Process sim("sim_stall", "usar_sim", {"--profile", "default"});
  ASSERT_TRUE(wait_until([&] { return !states.all().empty() && commands.matched() > 0; }, kEventDeadline)) << sim.output();
  // Answers each tick the sim reports, as a controller does, for `ticks` ticks.
  const auto drive = [&](std::uint64_t ticks) {
    for (std::uint64_t t = states.last().tick(), until = t + ticks; t < until; t = states.last().tick()) {
      commands.write(command("robot_1", 0.3, 0.0, t));
      if (!wait_until([&] { return states.last().tick() > t; }, kEventDeadline)) return false;
    }
    return true;
  };
  ASSERT_TRUE(drive(10)) << sim.output();
  ASSERT_TRUE(wait_until([&] { return !states.last().safe_stopped(); }, kEventDeadline)) << sim.output();
  const std::size_t from = states.all().size();
  const std::uint64_t stalled_at = states.last().tick();
  // The stall: 0.6 s, twice the command timeout, and under the 1-s bound past which the sim has
  // always continued from now.
  sim.signal(SIGSTOP);
  std::this_thread::sleep_for(600ms);
  sim.signal(SIGCONT);
  ASSERT_TRUE(drive(20)) << sim.output();
  const auto log = states.all();
  for (std::size_t i = from; i < log.size(); ++i)
    EXPECT_FALSE(log[i].state.safe_stopped()) << "tick " << log[i].state.tick() << " (stalled at tick " << stalled_at
                                              << "): " << log[i].state.stop_reason();
  // Control: unanswered, the robot is safe-stopped.
  ASSERT_TRUE(wait_until([&] { return states.last().safe_stopped(); }, kEventDeadline)) << sim.output();
  EXPECT_NE(std::string(states.last().stop_reason()).find("safe stop: no velocity command for"), std::string::npos);
  EXPECT_EQ(sim.stop(), 0) << sim.output();
}

TEST_F(SimOverDds, NaNAndOutOfLimitCommandsAreRefusedOrClampedAndReported) {
  StateLog states(*participant_, "robot_2");
  dds::Writer<msg::VelocityCommand_PubSubType> commands(*participant_, dds::topic::kCmdVel);
  Process sim("sim_bad_commands", "usar_sim", {"--profile", "default"});
  ASSERT_TRUE(wait_until([&] { return !states.all().empty() && commands.matched() > 0; }, kEventDeadline)) << sim.output();

  commands.write(command("robot_2", std::nan(""), 0.0, 0));
  ASSERT_TRUE(wait_until([&] { return states.last().refused_commands() >= 1; }, kEventDeadline)) << sim.output();
  EXPECT_NE(std::string(states.last().last_refusal()).find("not a finite number"), std::string::npos)
      << states.last().last_refusal();
  EXPECT_EQ(states.last().commanded_linear(), 0.0) << "a refused command is never applied";

  commands.write(command("robot_2", 5.0, -20.0, 0));
  ASSERT_TRUE(wait_until([&] { return states.last().clamped_commands() >= 1; }, kEventDeadline)) << sim.output();
  const msg::SimRobotState_ s = states.last();
  EXPECT_DOUBLE_EQ(s.commanded_linear(), profile_.sim.robot.max_linear);
  EXPECT_DOUBLE_EQ(s.commanded_angular(), -profile_.sim.robot.max_angular);
  EXPECT_NE(std::string(s.last_clamp()).find("clamped command (linear 5 m/s"), std::string::npos) << s.last_clamp();
  for (const auto& e : states.all()) EXPECT_LE(std::abs(e.state.applied_linear()), profile_.sim.robot.max_linear + 1e-12);

  // Commands for robots that do not exist change nothing and do not hurt the sim: it took the
  // next command after it (one writer, in order) for robot_2, and runs on.
  commands.write(command("robot_99", 0.1, 0.0, 0));
  commands.write(command("robot_2", 0.1, 0.0, 0));
  ASSERT_TRUE(wait_until([&] { return states.last().commanded_linear() == 0.1; }, kEventDeadline)) << sim.output();
  EXPECT_TRUE(sim.alive());
  EXPECT_EQ(sim.stop(), 0) << sim.output();
}

// sim.publish.robot_states: both: over the wire, every element of a tick's batch is the robot's
// per-robot sample of that tick, byte for byte (CDR), and each batch has every robot's state.
TEST_F(SimOverDds, TheBatchOfStatesCarriesTheSamePerRobotSamples) {
  std::mutex m;
  std::map<std::pair<std::string, std::uint64_t>, std::string> alone;      // (robot, tick) -> CDR
  std::map<std::uint64_t, std::vector<msg::SimRobotState_>> batches;      // tick -> elements
  dds::Reader<msg::SimRobotState_PubSubType>::Options so;
  so.on_sample = [&](const msg::SimRobotState_& st, const auto&) {
    std::lock_guard<std::mutex> l(m);
    alone[{st.robot_id(), st.tick()}] = dds::to_cdr<msg::SimRobotState_PubSubType>(st);
  };
  dds::Reader<msg::SimRobotState_PubSubType> per_robot(*participant_, dds::topic::kSimRobotState, so);
  dds::Reader<msg::SimRobotStates_PubSubType>::Options bo;
  bo.on_sample = [&](const msg::SimRobotStates_& b, const auto&) {
    std::lock_guard<std::mutex> l(m);
    batches[b.tick()] = b.states();
  };
  dds::Reader<msg::SimRobotStates_PubSubType> batch(*participant_, dds::topic::kSimRobotStates, bo);
  Process sim("sim_state_batch", "usar_sim", {"--profile", "default", "--set", "sim.publish.robot_states=both"});
  const std::size_t robots = profile_.world.generator.robots;
  // Ticks whose batch and every robot's own sample both arrived (the per-robot stream keeps the
  // last sample per robot, so a slow reader may miss some: those ticks are not compared).
  const auto complete_ticks = [&] {
    std::lock_guard<std::mutex> l(m);
    std::vector<std::uint64_t> ticks;
    for (const auto& [t, states] : batches) {
      bool all = states.size() == robots;
      for (const auto& st : states) all = all && alone.count({st.robot_id(), t}) > 0;
      if (all) ticks.push_back(t);
    }
    return ticks;
  };
  ASSERT_TRUE(wait_until([&] { return complete_ticks().size() >= 10; }, kEventDeadline)) << sim.output();
  std::lock_guard<std::mutex> l(m);
  std::size_t compared = 0;
  for (const auto& [t, states] : batches) {
    EXPECT_EQ(states.size(), robots) << "tick " << t << ": every robot's state is due at every tick";
    for (const auto& st : states) {
      EXPECT_EQ(st.tick(), t);
      const auto it = alone.find({st.robot_id(), t});
      if (it == alone.end()) continue;
      EXPECT_EQ(dds::to_cdr<msg::SimRobotState_PubSubType>(st), it->second) << st.robot_id() << " tick " << t;
      ++compared;
    }
  }
  EXPECT_GE(compared, 10 * robots);
  EXPECT_EQ(sim.stop(), 0) << sim.output();
}

TEST_F(SimOverDds, TheWorldIsPublishedOnceForLateJoiners) {
  Process sim("sim_world", "usar_sim", {"--profile", "default"});
  Latest<msg::SimClock_PubSubType> clock(*participant_, dds::topic::kClock, [](const auto&) { return std::string("clock"); });
  ASSERT_TRUE(wait_until([&] { return clock.has("clock") && clock.get("clock").tick() > 10; }, kEventDeadline))
      << sim.output();
  // Joined well after the world went out.
  dds::Participant late(profile_.dds, profile_.qos, profile_.time_scale(), "sim_dds_test_late");
  Latest<msg::WorldDescription_PubSubType> world(late, dds::topic::kTruthWorld, [](const auto&) { return std::string("w"); });
  Latest<msg::WorldInfo_PubSubType> info(late, dds::topic::kWorldInfo, [](const auto&) { return std::string("w"); });
  ASSERT_TRUE(wait_until([&] { return world.has("w") && info.has("w"); }, kEventDeadline)) << sim.output();
  const sim::World expected = sim::generate_world(profile_.world.generator);
  const msg::WorldDescription_ d = world.get("w");
  EXPECT_EQ(d.obstacles().size(), expected.obstacles.size());
  EXPECT_EQ(d.voids().size(), expected.voids.size());
  EXPECT_EQ(d.victims().size(), expected.victims.size());
  EXPECT_NEAR(d.obstacle_coverage(), profile_.world.generator.obstacle_coverage, 0.005);
  const sim::World from_yaml = sim::parse_world(d.yaml(), "WorldDescription_.yaml");
  ASSERT_EQ(from_yaml.obstacles.size(), expected.obstacles.size());
  EXPECT_EQ(from_yaml.obstacles[7].x, expected.obstacles[7].x);
  EXPECT_EQ(info.get("w").robots().size(), expected.robots.size());
  EXPECT_EQ(world.count("w"), 1u) << "published once";
  EXPECT_EQ(sim.stop(), 0) << sim.output();
}

}  // namespace
}  // namespace usar
