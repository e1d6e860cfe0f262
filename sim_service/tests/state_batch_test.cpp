// rt/usar/sim_robot_states (sim.publish.robot_states batch or both): every element of a tick's
// batch, after the batch went through CDR, is byte for byte the rt/usar/sim_robot_state sample the
// sim writes for that robot alone, in the same order, tick after tick, with refusals, clamps,
// deadline misses and safe stops in them; a tick with fewer states due carries only those.
#include <gtest/gtest.h>
#include <usar_idl/controlPubSubTypes.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "common/dds/cdr.h"
#include "sim_service/core/publish_rate.h"
#include "sim_service/core/simulation.h"
#include "sim_service/node/sim_convert.h"

namespace usar::sim {
namespace {

namespace msg = usar_msgs::msg::dds_;

World four_robots() {
  World w;
  w.width = w.height = 20.0;
  for (int i = 0; i < 4; ++i) w.robots.push_back({"robot_" + std::to_string(i + 1), {4.0 + 3.0 * i, 10.0, 0.0}});
  return w;
}

// The two ways of publishing the same run's states: per robot (CDR of each sample written) and
// in one batch per tick (the batch's CDR, decoded again as a reader gets it).
struct Published {
  std::vector<std::vector<std::string>> per_robot;  ///< per tick, the CDR of each sample, in write order
  std::vector<std::vector<std::string>> batched;    ///< per tick, the CDR of each decoded batch element
  std::vector<std::vector<std::string>> ids;        ///< per tick, the batch's robot ids
};

Published run(int ticks, const PublishConfig& pc) {
  Simulation sim(four_robots(), SimConfig{}, true);
  PublishRate rate_a(pc, sim.robot_count()), rate_b(pc, sim.robot_count());
  StateBatch batch("usar_sim");
  msg::SimRobotState_ alone;
  Published out;
  for (int t = 0; t < ticks; ++t) {
    // Commands that change the counters: a refusal, a clamp, a deadline miss, and robot_4
    // silent from tick 5 on (its safe stop after command_timeout_s).
    for (std::size_t i = 0; i < sim.robot_count(); ++i) {
      if (i == 3 && t >= 5) continue;
      const double v = (t == 7 && i == 0) ? std::nan("") : (t == 9 && i == 1) ? 5.0 : 0.2;
      sim.command(i, {v, 0.1}, sim.tick());
    }
    if (t == 11) sim.note_deadline_missed(2);
    const Tick tick = sim.tick();
    std::vector<std::string> a;
    batch.begin(tick);
    for (std::size_t i = 0; i < sim.robot_count(); ++i) {
      if (rate_a.state_due(i, tick, sim.actuator(i))) {
        fill_state(sim.robot_id(i), tick, sim.now(), sim.actuator(i), alone);
        a.push_back(dds::to_cdr<msg::SimRobotState_PubSubType>(alone));
      }
      if (rate_b.state_due(i, tick, sim.actuator(i))) batch.add(sim.robot_id(i), tick, sim.now(), sim.actuator(i));
    }
    std::vector<std::string> b, ids;
    if (!batch.empty()) {
      msg::SimRobotStates_ decoded;
      EXPECT_TRUE(dds::from_cdr<msg::SimRobotStates_PubSubType>(
          dds::to_cdr<msg::SimRobotStates_PubSubType>(batch.sample()), decoded));
      EXPECT_EQ(decoded.tick(), tick);
      EXPECT_EQ(decoded.source(), "usar_sim");
      for (const auto& s : decoded.states()) {
        b.push_back(dds::to_cdr<msg::SimRobotState_PubSubType>(s));
        ids.push_back(s.robot_id());
      }
    }
    out.per_robot.push_back(a);
    out.batched.push_back(b);
    out.ids.push_back(ids);
    sim.step();
  }
  return out;
}

TEST(StateBatch, EveryTickDecodesToTheSamePerRobotSamplesInTheSameOrder) {
  const Published p = run(40, PublishConfig{});
  std::size_t samples = 0;
  for (std::size_t t = 0; t < p.per_robot.size(); ++t) {
    ASSERT_EQ(p.batched[t].size(), p.per_robot[t].size()) << "tick " << t;
    for (std::size_t k = 0; k < p.per_robot[t].size(); ++k) EXPECT_EQ(p.batched[t][k], p.per_robot[t][k]) << "tick " << t << " #" << k;
    samples += p.per_robot[t].size();
  }
  EXPECT_EQ(samples, 40u * 4u);  // state_every_ticks 1: every robot at every tick
}

TEST(StateBatch, TicksWithFewerStatesDueCarryOnlyThoseAndNothingFromEarlierTicks) {
  // Every 5 ticks, plus changes at once: most ticks carry one or no state, after ticks with four.
  PublishConfig pc;
  pc.state_every_ticks = 5;
  const Published p = run(40, pc);
  bool fewer_after_more = false;
  for (std::size_t t = 0; t < p.per_robot.size(); ++t) {
    ASSERT_EQ(p.batched[t], p.per_robot[t]) << "tick " << t;
    if (t > 0 && !p.per_robot[t].empty() && p.per_robot[t].size() < p.per_robot[t - 1].size()) fewer_after_more = true;
  }
  EXPECT_TRUE(fewer_after_more) << "the run must have a tick with fewer states than the one before (the control case)";
  // The changes the commands caused reached the batch: robot_1's refusal at tick 7, robot_2's clamp at 9.
  ASSERT_GT(p.ids.size(), 9u);
  EXPECT_NE(std::find(p.ids[7].begin(), p.ids[7].end(), "robot_1"), p.ids[7].end());
  EXPECT_NE(std::find(p.ids[9].begin(), p.ids[9].end(), "robot_2"), p.ids[9].end());
}

TEST(StateBatch, ADifferentStateIsNotEqualSoTheComparisonCanFail) {
  // Control: the byte comparison above tells samples apart that differ in one counter.
  Simulation sim(four_robots(), SimConfig{}, true);
  msg::SimRobotState_ s;
  fill_state(sim.robot_id(0), 0, sim.now(), sim.actuator(0), s);
  const std::string before = dds::to_cdr<msg::SimRobotState_PubSubType>(s);
  sim.note_deadline_missed(0);
  fill_state(sim.robot_id(0), 0, sim.now(), sim.actuator(0), s);
  EXPECT_NE(dds::to_cdr<msg::SimRobotState_PubSubType>(s), before);
}

}  // namespace
}  // namespace usar::sim
