// Lockstep determinism over DDS: two runs of usar_sim (lockstep clock) with
// usar_controller driving the same world's three robots autonomously give
// identical trajectories, tick for tick.
#include <gtest/gtest.h>
#include <usar_idl/simPubSubTypes.h>

#include <cmath>
#include <map>
#include <mutex>

#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "system/profile/profile.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using testing::Process;
using namespace std::chrono_literals;

struct Pose {
  double x, y, theta;
  bool operator==(const Pose& o) const { return x == o.x && y == o.y && theta == o.theta; }
};
using Trajectories = std::map<std::string, std::map<std::uint64_t, Pose>>;

struct Recording {
  Trajectories truth;
  std::uint64_t timeouts = 0;
  std::uint64_t last_tick = 0;
};

Recording run_once(const std::string& name, const std::vector<std::string>& overrides) {
  const Profile profile = load_profile("lockstep", overrides);
  dds::Participant p(profile.dds, profile.qos, profile.time_scale(), "lockstep_test_" + name);
  Recording run;
  std::mutex m;
  dds::Reader<msg::GroundTruthRobot_PubSubType>::Options o;
  o.on_sample = [&](const msg::GroundTruthRobot_& t, const auto&) {
    std::lock_guard<std::mutex> l(m);
    run.truth[t.robot_id()][t.tick()] = {t.pose().x(), t.pose().y(), t.pose().theta()};
  };
  dds::Reader<msg::GroundTruthRobot_PubSubType> truth(p, dds::topic::kTruthRobots, o);
  dds::Reader<msg::SimClock_PubSubType>::Options co;
  co.on_sample = [&](const msg::SimClock_& c, const auto&) {
    std::lock_guard<std::mutex> l(m);
    run.timeouts = std::max(run.timeouts, c.lockstep_timeouts());
    run.last_tick = std::max(run.last_tick, c.tick());
  };
  dds::Reader<msg::SimClock_PubSubType> clock(p, dds::topic::kClock, co);
  std::vector<std::string> args{"--profile", "lockstep"};
  for (const auto& s : overrides) args.insert(args.end(), {"--set", s});
  auto controller_args = args;
  controller_args.insert(controller_args.end(), {"--robots", "robot_1,robot_2,robot_3"});
  // The sim holds tick 0 until every controller has answered it: start the
  // controller only once this recorder hears the sim, so it records every tick.
  Process sim(name + "_sim", "usar_sim", args);
  EXPECT_TRUE(testing::wait_until([&] { return truth.matched() > 0 && clock.matched() > 0; }, 20s)) << sim.output();
  Process controller(name + "_controller", "usar_controller", controller_args);
  // The sim ends the run itself after sim.clock.max_duration_s of sim time.
  const int sim_exit = sim.wait(120s);
  EXPECT_EQ(sim_exit, 0) << sim.output();
  EXPECT_EQ(controller.stop(), 0) << controller.output();
  std::lock_guard<std::mutex> l(m);
  return run;
}

TEST(Lockstep, TwoRunsOfTheSameWorldAndSeedGiveIdenticalTrajectories) {
  // qos.state.history: the truth writer keeps every tick until this recorder has it.
  const std::vector<std::string> overrides{"sim.clock.max_duration_s=20", "controller.mediator.mode=autonomous",
                                           "world.generator.seed=4", "world.generator.obstacle_coverage=0.15",
                                           "qos.state.history=1000"};
  const Recording a = run_once("first", overrides);
  const Recording b = run_once("second", overrides);
  ASSERT_EQ(a.timeouts, 0u) << "a timed-out tick is not deterministic";
  ASSERT_EQ(b.timeouts, 0u);
  ASSERT_EQ(a.truth.size(), 3u);
  ASSERT_EQ(b.truth.size(), 3u);
  // 20 s of sim time = ticks 0 .. 199, every one recorded in both runs.
  std::size_t moved = 0;
  for (const auto& [robot, ticks] : a.truth) {
    const auto& other = b.truth.at(robot);
    EXPECT_EQ(ticks.size(), 200u) << robot;
    EXPECT_EQ(other.size(), 200u) << robot;
    std::size_t common = 0;
    for (const auto& [tick, pose] : ticks) {
      const auto it = other.find(tick);
      if (it == other.end()) continue;
      ++common;
      ASSERT_TRUE(pose == it->second) << robot << " tick " << tick << ": (" << pose.x << ", " << pose.y << ", "
                                      << pose.theta << ") vs (" << it->second.x << ", " << it->second.y << ", "
                                      << it->second.theta << ")";
    }
    EXPECT_EQ(common, 200u) << robot << ": ticks recorded by both runs";
    const Pose& start = ticks.begin()->second;
    const Pose& end = ticks.rbegin()->second;
    if (std::hypot(end.x - start.x, end.y - start.y) > 0.5) ++moved;
  }
  EXPECT_GE(moved, 2u) << "the robots actually drove (autonomous explore)";
}

}  // namespace
}  // namespace usar
