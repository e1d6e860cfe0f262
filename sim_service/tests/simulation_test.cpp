// The simulation core in time: command validation (NaN refused, limits
// clamped, both reported), acceleration limits, the sim-time safe stop,
// determinism, and the odometry drift model.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "sim_service/core/generator.h"
#include "sim_service/core/publish_rate.h"
#include "sim_service/core/simulation.h"

namespace usar::sim {
namespace {

World one_robot() {
  World w;
  w.width = w.height = 20.0;
  w.robots.push_back({"robot_1", {10.0, 10.0, 0.0}});
  return w;
}

TEST(Commands, NaNAndInfinityAreRefusedAndThePreviousCommandStays) {
  Simulation sim(one_robot(), SimConfig{}, true);
  EXPECT_EQ(sim.command(0, {0.3, 0.1}, 0).verdict, CommandVerdict::kAccepted);
  const CommandResult r = sim.command(0, {std::nan(""), 0.0}, 0);
  EXPECT_EQ(r.verdict, CommandVerdict::kRefused);
  EXPECT_NE(r.reason.find("not a finite number"), std::string::npos) << r.reason;
  EXPECT_EQ(sim.command(0, {0.1, std::numeric_limits<double>::infinity()}, 0).verdict, CommandVerdict::kRefused);
  const ActuatorState& a = sim.actuator(0);
  EXPECT_EQ(a.refused, 2u);
  EXPECT_EQ(a.last_refusal.find("refused command"), 0u) << a.last_refusal;
  EXPECT_DOUBLE_EQ(a.commanded.linear, 0.3);
  EXPECT_DOUBLE_EQ(a.commanded.angular, 0.1);
  sim.step();
  EXPECT_TRUE(std::isfinite(sim.truth(0).pose.x));
}

TEST(Commands, OutOfLimitValuesAreClampedAndReported) {
  SimConfig cfg;
  Simulation sim(one_robot(), cfg, true);
  const CommandResult r = sim.command(0, {3.0, -9.0}, 0);
  EXPECT_EQ(r.verdict, CommandVerdict::kClamped);
  const ActuatorState& a = sim.actuator(0);
  EXPECT_EQ(a.clamped, 1u);
  EXPECT_DOUBLE_EQ(a.commanded.linear, cfg.robot.max_linear);
  EXPECT_DOUBLE_EQ(a.commanded.angular, -cfg.robot.max_angular);
  EXPECT_NE(a.last_clamp.find("clamped command (linear 3 m/s"), std::string::npos) << a.last_clamp;
  for (int t = 0; t < 30; ++t) {
    sim.command(0, {3.0, 0.0}, sim.tick());
    sim.step();
    EXPECT_LE(std::abs(sim.truth(0).speed), cfg.robot.max_linear + 1e-6);
  }
}

TEST(Commands, AccelerationIsLimited) {
  SimConfig cfg;
  Simulation sim(one_robot(), cfg, true);
  const double dv = cfg.robot.max_linear_accel * cfg.clock.tick_s;
  for (int t = 1; t <= 8; ++t) {
    sim.command(0, {0.5, 0.0}, sim.tick());
    sim.step();
    EXPECT_NEAR(sim.actuator(0).applied.linear, std::min(0.5, t * dv), 1e-12);
  }
}

TEST(SafeStop, CommandsThatStopLeadToAStopWithinTheTimeoutOfSimTime) {
  SimConfig cfg;
  Simulation sim(one_robot(), cfg, true);
  EXPECT_EQ(sim.actuator(0).stop_reason, "no velocity command received yet");
  for (int t = 0; t < 10; ++t) {
    sim.command(0, {0.4, 0.0}, sim.tick());
    sim.step();
  }
  ASSERT_FALSE(sim.actuator(0).safe_stopped);
  const SimTime last = sim.actuator(0).last_command_time;
  // No more commands: the robot keeps its command until command_timeout_s has passed, then stops.
  while (!sim.actuator(0).safe_stopped) {
    ASSERT_LT((sim.now() - last).seconds(), cfg.command_timeout_s + 1e-9) << "still driving past the timeout";
    EXPECT_NEAR(sim.actuator(0).applied.linear, 0.4, 1e-12);
    sim.step();
  }
  // The stop was decided at the first tick that started command_timeout_s after the last command.
  EXPECT_NEAR((sim.now() - last).seconds(), cfg.command_timeout_s + cfg.clock.tick_s, 1e-9);
  const std::string& why = sim.actuator(0).stop_reason;
  EXPECT_NE(why.find("safe stop: no velocity command for 0.3 s of sim time"), std::string::npos) << why;
  EXPECT_TRUE(sim.truth(0).safe_stopped);
  for (int t = 0; t < 10; ++t) sim.step();
  EXPECT_DOUBLE_EQ(sim.actuator(0).applied.linear, 0.0);
  EXPECT_LT(std::abs(sim.truth(0).speed), 1e-6);
  // A new command ends the safe stop.
  sim.command(0, {0.2, 0.0}, sim.tick());
  EXPECT_FALSE(sim.actuator(0).safe_stopped);
  EXPECT_TRUE(sim.actuator(0).stop_reason.empty());
}

TEST(SafeStop, RefusedCommandsDoNotKeepARobotAlive) {
  SimConfig cfg;
  Simulation sim(one_robot(), cfg, true);
  sim.command(0, {0.4, 0.0}, 0);
  for (int t = 0; t < 6; ++t) {
    sim.command(0, {std::nan(""), 0.0}, sim.tick());
    sim.step();
  }
  EXPECT_TRUE(sim.actuator(0).safe_stopped);
  EXPECT_EQ(sim.actuator(0).refused, 6u);
}

TEST(SafeStop, DeadlineMissesAreCountedButDoNotStop) {
  Simulation sim(one_robot(), SimConfig{}, true);
  sim.command(0, {0.4, 0.0}, 0);
  sim.note_deadline_missed(0);
  sim.note_deadline_missed(0);
  sim.step();
  EXPECT_EQ(sim.actuator(0).deadline_misses, 2u);
  EXPECT_FALSE(sim.actuator(0).safe_stopped) << "the sim-time rule alone decides";
}

/// Runs a generated world with a fixed command pattern and returns every pose of every tick.
std::vector<Pose2D> run(const World& w, const SimConfig& cfg) {
  Simulation sim(w, cfg, true);
  std::vector<Pose2D> out;
  Perception p;
  for (int t = 0; t < 150; ++t) {
    for (std::size_t i = 0; i < sim.robot_count(); ++i) {
      sim.perceive(i, p);
      // A deterministic reactive rule driven by the sensors.
      float ahead = std::numeric_limits<float>::infinity();
      for (std::size_t k = 120; k < 240; ++k) ahead = std::min(ahead, p.laser.ranges[k]);
      sim.command(i, ahead < 0.7f ? Velocity{0.0, 1.0} : Velocity{0.5, 0.1 * static_cast<double>(i)}, sim.tick());
    }
    sim.step();
    for (std::size_t i = 0; i < sim.robot_count(); ++i) out.push_back(sim.truth(i).pose);
  }
  return out;
}

TEST(Determinism, SameWorldSameCommandsSameTrajectories) {
  GeneratorConfig g;
  g.seed = 5;
  g.obstacle_coverage = 0.15;
  const World w = generate_world(g);
  SimConfig cfg;
  cfg.laser.noise_sd_m = 0.01;
  const auto a = run(w, cfg), b = run(w, cfg);
  ASSERT_EQ(a.size(), b.size());
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].x, b[k].x) << k;
    ASSERT_EQ(a[k].y, b[k].y) << k;
    ASSERT_EQ(a[k].theta, b[k].theta) << k;
  }
  cfg.noise_seed = 2;  // other sensor noise, other decisions somewhere
  const auto c = run(w, cfg);
  bool differs = false;
  for (std::size_t k = 0; k < a.size() && !differs; ++k) differs = a[k].x != c[k].x;
  EXPECT_TRUE(differs);
}

TEST(Odometry, PerfectByDefaultDriftingWhenEnabled) {
  SimConfig cfg;
  Simulation perfect(one_robot(), cfg, true);
  cfg.odometry.drift = true;
  cfg.odometry.linear_noise_per_m = 0.05;
  cfg.odometry.angular_noise_per_rad = 0.05;
  Simulation drifting(one_robot(), cfg, true), again(one_robot(), cfg, true);
  Perception p, q, r;
  double last_error = 0.0;
  for (int t = 0; t < 100; ++t) {
    for (Simulation* s : {&perfect, &drifting, &again}) {
      s->command(0, {0.3, 0.2}, s->tick());
      s->step();
    }
    perfect.perceive(0, p);
    drifting.perceive(0, q);
    again.perceive(0, r);
    EXPECT_EQ(p.pose.x, perfect.truth(0).pose.x);
    EXPECT_EQ(p.pose.theta, perfect.truth(0).pose.theta);
    EXPECT_EQ(q.pose.x, r.pose.x) << "seeded";
    last_error = (q.pose.position() - drifting.truth(0).pose.position()).norm();
  }
  EXPECT_GT(last_error, 0.01) << "after ~3 m of driving the odometry has drifted";
  EXPECT_LT(last_error, 1.0);
}

TEST(PublishRate, EveryTickByDefault) {
  PublishRate r(PublishConfig{}, 2);
  ActuatorState a;
  for (Tick t = 0; t < 5; ++t) {
    EXPECT_TRUE(r.clock_due(t, 0));
    EXPECT_TRUE(r.state_due(0, t, a));
    EXPECT_TRUE(r.state_due(1, t, a));
  }
}

// Trials publish the clock and actuator states every 5th tick, but never late what a reader
// acts on: a new lockstep timeout count, a safe stop, a refused or clamped command.
TEST(PublishRate, LessOftenButAtOnceWhenSomethingAReaderActsOnChanged) {
  PublishRate r(PublishConfig{5, 5}, 2);
  ActuatorState a;
  std::vector<Tick> clock, state;
  for (Tick t = 0; t <= 10; ++t) {
    if (r.clock_due(t, t == 7 ? 1 : t > 7 ? 1 : 0)) clock.push_back(t);  // a lockstep timeout at tick 7
    if (t == 3) {
      a.safe_stopped = true;
      a.stop_reason = "commands lapsed";
    }
    if (t == 4) ++a.refused;
    if (r.state_due(0, t, a)) state.push_back(t);
  }
  EXPECT_EQ(clock, std::vector<Tick>({0, 5, 7, 10}));
  EXPECT_EQ(state, std::vector<Tick>({0, 3, 4, 5, 10}));
  // Each robot on its own: robot 1 has not been published yet, so its first state goes out.
  EXPECT_TRUE(r.state_due(1, 11, a));
  EXPECT_FALSE(r.state_due(1, 12, a));
}

// The trials: states at exactly the period's ticks, so a lockstep reader knows which carry one.
TEST(PublishRate, OnlyAtThePeriodsTicksWithoutStateOnChange) {
  PublishConfig c{5, 5};
  c.state_on_change = false;
  PublishRate r(c, 1);
  ActuatorState a;
  std::vector<Tick> state;
  for (Tick t = 0; t <= 10; ++t) {
    if (t == 3) a.safe_stopped = true;
    if (r.state_due(0, t, a)) state.push_back(t);
  }
  EXPECT_EQ(state, std::vector<Tick>({0, 5, 10}));
}

}  // namespace
}  // namespace usar::sim
