// Three autonomous robots explore a generated 5 %-coverage world with the real
// simulation (lockstep): within 5 simulated minutes they must have searched at
// least half of its free area, and no robot may stay wedged for more than 30 s.
// Coverage and wedging are measured here, on ground truth (the test may read
// it; the controllers may not): the free area that has been inside some
// robot's camera view within 3 m with line of sight (sim_service/core/coverage.h).
#include <gtest/gtest.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <atomic>
#include <cstdio>
#include <map>
#include <memory>
#include <mutex>

#include "common/core/sim_time.h"
#include "common/dds/endpoint.h"
#include "system/profile/profile.h"
#include "sim_service/core/coverage.h"
#include "tests/support/process.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using testing::Process;
using testing::wait_until;
using namespace std::chrono_literals;

constexpr double kTickS = 0.1;
constexpr Tick kFiveMinutes = 3000;

sim::World from_truth(const msg::WorldDescription_& d) {
  sim::World w;
  w.name = d.name();
  w.width = d.width();
  w.height = d.height();
  for (const auto& b : d.obstacles()) w.obstacles.push_back({b.x(), b.y(), b.width(), b.height(), b.theta()});
  return w;
}

// Everything the test measures, fed from Fast DDS's listener threads.
struct GroundTruth {
  std::mutex mutex;
  std::unique_ptr<sim::World> world;
  std::unique_ptr<sim::CoverageTracker> coverage;
  std::map<std::string, Tick> wedged_since;   // first tick of the current wedged run
  std::map<std::string, Tick> longest_wedged; // ticks
  std::map<std::string, Tick> last_tick;
  double coverage_at_5min = -1.0;
  double obstacle_coverage = 0.0;

  void on_world(const msg::WorldDescription_& d) {
    std::lock_guard<std::mutex> l(mutex);
    if (world) return;
    world = std::make_unique<sim::World>(from_truth(d));
    obstacle_coverage = d.obstacle_coverage();
    coverage = std::make_unique<sim::CoverageTracker>(*world, sim::CoverageTracker::Params{});
  }
  void on_robot(const msg::GroundTruthRobot_& t) {
    std::lock_guard<std::mutex> l(mutex);
    if (!coverage || t.tick() > kFiveMinutes) return;
    coverage->observe(Pose2D{t.pose().x(), t.pose().y(), t.pose().theta()});
    last_tick[t.robot_id()] = std::max(last_tick[t.robot_id()], static_cast<Tick>(t.tick()));
    auto& since = wedged_since[t.robot_id()];
    if (t.wedged()) {
      if (since == 0) since = t.tick() + 1;  // +1: 0 means "not wedged"
      longest_wedged[t.robot_id()] = std::max(longest_wedged[t.robot_id()], t.tick() + 1 - since);
    } else {
      since = 0;
    }
    if (t.tick() == kFiveMinutes) coverage_at_5min = coverage->coverage();
  }
};

class ExploreTest : public ::testing::TestWithParam<int> {};

TEST_P(ExploreTest, ThreeAutonomousRobotsSearchHalfOfAFivePercentWorldInFiveMinutes) {
  const int seed = GetParam();
  const std::vector<std::string> common{"--profile", "lockstep",
                                        "--set", "world.generator.obstacle_coverage=0.05",
                                        "--set", "world.generator.seed=" + std::to_string(seed),
                                        "--set", "world.robots=3",
                                        "--set", "controller.mediator.mode=autonomous",
                                        "--set", "sim.clock.max_duration_s=301"};
  const Profile profile = load_profile("lockstep");  // USAR_DOMAIN isolates this test
  dds::Participant observer(profile.dds, profile.qos, profile.time_scale(), "explore_test_observer");
  GroundTruth truth;
  dds::Reader<msg::WorldDescription_PubSubType>::Options wo;
  wo.on_sample = [&](const msg::WorldDescription_& d, const auto&) { truth.on_world(d); };
  dds::Reader<msg::WorldDescription_PubSubType> world_reader(observer, dds::topic::kTruthWorld, wo);
  dds::Reader<msg::GroundTruthRobot_PubSubType>::Options ro;
  ro.on_sample = [&](const msg::GroundTruthRobot_& t, const auto&) { truth.on_robot(t); };
  QosRole deep = profile.qos.state;
  deep.history_depth = 1000;  // lockstep runs fast: keep every pose until the callback has it
  ro.role = deep;
  dds::Reader<msg::GroundTruthRobot_PubSubType> robot_reader(observer, dds::topic::kTruthRobots, ro);
  // Every controller answers every lockstep tick: the sim counts the ticks that started without all answers.
  std::atomic<std::uint64_t> lockstep_timeouts{0};
  std::atomic<std::uint64_t> clock_ticks{0};
  dds::Reader<msg::SimClock_PubSubType>::Options co;
  co.on_sample = [&](const msg::SimClock_& c, const auto&) {
    lockstep_timeouts = std::max<std::uint64_t>(lockstep_timeouts, c.lockstep_timeouts());
    clock_ticks = std::max<std::uint64_t>(clock_ticks, c.tick());
  };
  dds::Reader<msg::SimClock_PubSubType> clock_reader(observer, dds::topic::kClock, co);

  Process sim("explore_sim_" + std::to_string(seed), "usar_sim", common);
  std::vector<std::unique_ptr<Process>> controllers;
  for (const char* id : {"robot_1", "robot_2", "robot_3"}) {
    auto args = common;
    args.insert(args.end(), {"--robots", id});
    controllers.push_back(std::make_unique<Process>(std::string("explore_") + id + "_" + std::to_string(seed),
                                                    "usar_controller", args));
  }
  const auto logs = [&] {
    std::string s = "--- sim ---\n" + sim.output();
    for (auto& c : controllers) s += "\n--- controller ---\n" + c->output();
    return s;
  };
  // The sim ends by itself after 301 s of sim time.
  const int sim_exit = sim.wait(110s);
  ASSERT_EQ(sim_exit, 0) << "the simulation did not finish 5 minutes in time\n" << logs();
  for (auto& c : controllers) EXPECT_EQ(c->stop(), 0) << c->output();

  std::lock_guard<std::mutex> l(truth.mutex);
  ASSERT_TRUE(truth.coverage) << "no ground-truth world received";
  for (const char* id : {"robot_1", "robot_2", "robot_3"}) ASSERT_GE(truth.last_tick[id], kFiveMinutes) << id;
  std::printf("seed %d: obstacle coverage %.3f, searched %.1f %% of the free area in 5 min; longest wedged %.1f / %.1f / %.1f s\n",
              seed, truth.obstacle_coverage, 100.0 * truth.coverage_at_5min,
              kTickS * static_cast<double>(truth.longest_wedged["robot_1"]),
              kTickS * static_cast<double>(truth.longest_wedged["robot_2"]),
              kTickS * static_cast<double>(truth.longest_wedged["robot_3"]));
  EXPECT_GE(truth.coverage_at_5min, 0.5) << "seed " << seed;
  for (const auto& [id, ticks] : truth.longest_wedged)
    EXPECT_LE(kTickS * static_cast<double>(ticks), 30.0) << id << " was wedged for " << kTickS * ticks << " s";
  EXPECT_GE(clock_ticks.load(), kFiveMinutes);
  EXPECT_EQ(lockstep_timeouts.load(), 0u) << "ticks started without every controller's answer";
}

INSTANTIATE_TEST_SUITE_P(Seeds, ExploreTest, ::testing::Values(1, 2, 3));

}  // namespace
}  // namespace usar
