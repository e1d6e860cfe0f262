// Bullet physics of the arena: robots wedge in gaps narrower than themselves
// (what the stuck recogniser sees), never end a tick inside an obstacle, and
// never jump.
#include <gtest/gtest.h>

#include <cmath>

#include "common/core/rng.h"
#include "sim_service/core/box_geometry.h"
#include "sim_service/core/generator.h"
#include "sim_service/core/physics.h"
#include "sim_service/core/ray_caster.h"
#include "sim_service/core/simulation.h"

namespace usar::sim {
namespace {

/// Two obstacles `gap` m apart (edge to edge) and a robot 6 m before them, heading for the gap's centre.
World gap_world(double gap, double heading = 0.0) {
  World w;
  w.width = w.height = 20.0;
  const double half = gap / 2 + 0.25;
  w.obstacles.push_back({10.0, 10.0 - half, 0.5, 0.5, 0.0});
  w.obstacles.push_back({10.0, 10.0 + half, 0.5, 0.5, 0.0});
  w.robots.push_back({"robot_1", {4.0, 10.0 - 6.0 * std::tan(heading), heading}});
  return w;
}

/// The most any robot overlaps any box (static or another robot) right now.
double worst_penetration(const std::vector<Box>& statics, const std::vector<Pose2D>& poses, double size) {
  double worst = 0.0;
  for (std::size_t i = 0; i < poses.size(); ++i) {
    const Box body = robot_box(poses[i], size);
    for (const Box& b : statics) worst = std::max(worst, box_penetration(body, b));
    for (std::size_t j = i + 1; j < poses.size(); ++j) worst = std::max(worst, box_penetration(body, robot_box(poses[j], size)));
  }
  return worst;
}

TEST(Physics, RobotDrivenIntoANarrowGapStaysWedgedWithItsWheelsCommanded) {
  for (const double heading : {0.0, 0.15}) {  // straight in, and at an angle
    Simulation sim(gap_world(0.30, heading), SimConfig{}, true);
    std::vector<Vec2> history;
    for (int t = 0; t < 200; ++t) {  // 20 s at full speed: the robot reaches the gap after ~11 s
      sim.command(0, {0.5, 0.0}, sim.tick());
      sim.step();
      history.push_back(sim.truth(0).pose.position());
    }
    const TruthState s = sim.truth(0);
    EXPECT_LT(s.pose.x, 10.0 - 0.25) << "its centre never reaches the obstacles' front faces (heading " << heading << ")";
    EXPECT_TRUE(s.in_contact);
    EXPECT_TRUE(s.wedged);
    EXPECT_NEAR(sim.actuator(0).applied.linear, 0.5, 1e-9) << "its wheels are still commanded forward";
    // What the stuck recogniser looks for: the position equals that of 4 cycles earlier.
    const Vec2 now = history.back(), before = history[history.size() - 5];
    EXPECT_LT((now - before).norm(), 1e-3) << "heading " << heading;
    Perception p;
    sim.perceive(0, p);
    EXPECT_LT(std::abs(p.linear), 0.01) << "its measured speed is ~0";
  }
}

TEST(Physics, RobotDrivesThroughAGapWiderThanItself) {
  Simulation sim(gap_world(0.60), SimConfig{}, true);
  for (int t = 0; t < 200; ++t) {
    sim.command(0, {0.5, 0.0}, sim.tick());
    sim.step();
  }
  EXPECT_GT(sim.truth(0).pose.x, 12.0);
  EXPECT_FALSE(sim.truth(0).wedged);
}

TEST(Physics, RobotsNeverEndATickInsideAnObstacleAndNeverJump) {
  // Property over random runs: random commands (including full speed into walls,
  // spinning in corners, robots pushing robots) in generated worlds. Bullet finds
  // contacts once bodies overlap, so a robot may sink in by what its fastest
  // point travels in one substep: (max_linear + max_angular * half diagonal) * tick / substeps.
  const RobotBodyConfig body;
  const SimConfig cfg;
  const double half_diagonal = body.size_m * std::sqrt(0.5);
  const double tolerance = (body.max_linear + body.max_angular * half_diagonal) * cfg.clock.tick_s / cfg.clock.physics_substeps;
  ASSERT_LE(tolerance, 0.0101) << "the default substeps keep penetration within 1 cm";
  double worst = 0.0, longest = 0.0;
  int contacts = 0;
  for (std::uint32_t seed = 1; seed <= 12; ++seed) {
    GeneratorConfig g;
    g.seed = seed;
    g.obstacle_coverage = 0.05 * (1 + seed % 4);
    g.robots = 6;
    World w = generate_world(g);
    const std::vector<Box> statics = static_boxes(w);
    Physics physics(statics, w.robots, body);
    Rng rng(seed);
    std::vector<double> v(w.robots.size()), om(w.robots.size());
    std::vector<Pose2D> before, after;
    physics.poses(before);
    for (int t = 0; t < 400; ++t) {
      if (t % 15 == 0)
        for (std::size_t i = 0; i < v.size(); ++i) {
          v[i] = rng.uniform() < 0.8 ? body.max_linear : -body.max_linear;
          om[i] = rng.uniform() < 0.5 ? rng.uniform(-body.max_angular, body.max_angular) : 0.0;
        }
      for (std::size_t i = 0; i < v.size(); ++i) physics.set_drive(i, v[i], om[i]);
      physics.step(cfg.clock.tick_s, cfg.clock.physics_substeps);
      physics.poses(after);
      const double pen = worst_penetration(statics, after, body.size_m);
      worst = std::max(worst, pen);
      ASSERT_LE(pen, tolerance) << w.name << " tick " << t;
      for (std::size_t i = 0; i < after.size(); ++i) {
        contacts += physics.in_contact(i) ? 1 : 0;
        for (const Box& b : statics) ASSERT_FALSE(point_in_box(after[i].position(), b)) << "centre inside a box";
        // No teleporting: never farther than full speed for a tick (plus what a push-out can add).
        const double moved = (after[i].position() - before[i].position()).norm();
        longest = std::max(longest, moved);
        ASSERT_LE(moved, body.max_linear * cfg.clock.tick_s + tolerance) << w.name << " tick " << t;
        ASSERT_LE(std::abs(wrap_angle(after[i].theta - before[i].theta)), body.max_angular * cfg.clock.tick_s + 0.1);
      }
      before.swap(after);
    }
  }
  EXPECT_GT(contacts, 1000) << "the runs must actually hit things";
  RecordProperty("worst_penetration_m", std::to_string(worst));
  RecordProperty("longest_tick_move_m", std::to_string(longest));
}

TEST(Physics, RobotsPushEachOtherButDoNotPassThrough) {
  World w;
  w.width = w.height = 20.0;
  w.robots.push_back({"robot_1", {8.0, 10.0, 0.0}});
  w.robots.push_back({"robot_2", {9.0, 10.0, kPi}});
  Simulation sim(w, SimConfig{}, true);
  for (int t = 0; t < 50; ++t) {
    sim.command(0, {0.5, 0.0}, sim.tick());
    sim.command(1, {0.5, 0.0}, sim.tick());
    sim.step();
    const double gap = sim.truth(1).pose.x - sim.truth(0).pose.x;
    ASSERT_GT(gap, 0.4 - 0.011) << "tick " << t;
  }
  EXPECT_TRUE(sim.truth(0).in_contact);
  EXPECT_TRUE(sim.truth(0).wedged) << "head to head at equal force, neither moves";
}

}  // namespace
}  // namespace usar::sim
