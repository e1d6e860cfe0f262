// Bullet physics of the arena: robots wedge in gaps narrower than themselves
// (what the stuck recogniser sees), never end a tick inside an obstacle, and
// never jump.
#include <gtest/gtest.h>

#include <algorithm>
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


// sim.contact: stall (Player/Stage's position model): a move that would overlap
// anything is not made; the robot stalls where it is until a free move.

SimConfig stall_config() {
  SimConfig c;
  c.contact = ContactModel::kStall;
  return c;
}

/// A wall 0.2 m thick whose face is at x = 10 (y 6 .. 14), and a robot at (8, 10) heading `heading`.
World wall_world(double heading) {
  World w;
  w.width = w.height = 20.0;
  w.obstacles.push_back({10.1, 10.0, 0.2, 8.0, 0.0});
  w.robots.push_back({"robot_1", {8.0, 10.0, heading}});
  return w;
}

/// Commands robot 0 (linear m/s, angular rad/s) for `ticks` ticks; robot 0's truth after each tick.
std::vector<TruthState> drive(Simulation& sim, int ticks, double linear, double angular = 0.0) {
  std::vector<TruthState> out;
  for (int t = 0; t < ticks; ++t) {
    sim.command(0, {linear, angular}, sim.tick());
    sim.step();
    out.push_back(sim.truth(0));
  }
  return out;
}

/// The first tick whose truth is in contact, or -1.
int first_contact(const std::vector<TruthState>& run) {
  for (std::size_t t = 0; t < run.size(); ++t)
    if (run[t].in_contact) return static_cast<int>(t);
  return -1;
}

bool same_pose(const Pose2D& a, const Pose2D& b) { return a.x == b.x && a.y == b.y && a.theta == b.theta; }

TEST(Stall, RobotDrivenIntoAWallStopsAtContactAndStays) {
  SimConfig cfg = stall_config();
  cfg.odometry.drift = true;  // odometry integrates motion: it must not move either
  Simulation sim(wall_world(0.0), cfg, true);
  const std::vector<TruthState> run = drive(sim, 150, 0.5);
  const int hit = first_contact(run);
  ASSERT_GT(hit, 0) << "it reaches the wall";
  const double substep_move = cfg.robot.max_linear * cfg.clock.tick_s / cfg.clock.physics_substeps;
  for (std::size_t t = static_cast<std::size_t>(hit); t < run.size(); ++t) {
    EXPECT_TRUE(same_pose(run[t].pose, run[static_cast<std::size_t>(hit)].pose)) << "tick " << t;
    EXPECT_TRUE(run[t].in_contact) << "tick " << t;
    EXPECT_TRUE(run[t].wedged) << "tick " << t;
    EXPECT_EQ(run[t].speed, 0.0) << "tick " << t;
  }
  const double front = run.back().pose.x + cfg.robot.size_m / 2;
  EXPECT_LE(front, 10.0) << "never inside the wall";
  EXPECT_GT(front, 10.0 - substep_move - 1e-9) << "stopped within one substep's move of the wall";
  EXPECT_EQ(run.back().pose.theta, 0.0) << "no turn of its own";
  Perception p;
  sim.perceive(0, p);
  EXPECT_EQ(p.linear, 0.0);
  EXPECT_EQ(p.angular, 0.0);
  const Pose2D odom = p.pose;
  drive(sim, 20, 0.5);
  sim.perceive(0, p);
  EXPECT_TRUE(same_pose(p.pose, odom)) << "odometry does not move while stalled";
  EXPECT_NEAR(sim.actuator(0).applied.linear, 0.5, 1e-9) << "its wheels are still commanded forward";
}

TEST(Stall, RobotHittingAWallAtAnAngleDoesNotSlideWhereBulletSlides) {
  const double heading = 0.5;  // rad: 29 deg off the wall's normal
  Simulation bullet(wall_world(heading), SimConfig{}, true), stall(wall_world(heading), stall_config(), true);
  const std::vector<TruthState> b = drive(bullet, 150, 0.5), s = drive(stall, 150, 0.5);
  const int bhit = first_contact(b), shit = first_contact(s);
  ASSERT_GT(bhit, 0);
  ASSERT_GT(shit, 0);
  const double bullet_slide = (b.back().pose.position() - b[static_cast<std::size_t>(bhit)].pose.position()).norm();
  EXPECT_GT(bullet_slide, 0.05) << "Bullet's solver lets it slide along the wall";
  for (std::size_t t = static_cast<std::size_t>(shit); t < s.size(); ++t) {
    EXPECT_TRUE(same_pose(s[t].pose, s[static_cast<std::size_t>(shit)].pose)) << "tick " << t;
    EXPECT_TRUE(s[t].wedged) << "tick " << t;
  }
  EXPECT_EQ(s.back().pose.theta, heading) << "it is not turned by the wall either";
  EXPECT_EQ(box_penetration(robot_box(s.back().pose, 0.4), stall.world().obstacles[0]), 0.0);
  RecordProperty("bullet_slide_m", std::to_string(bullet_slide));
}

TEST(Stall, AReverseCommandFreesAStalledRobot) {
  Simulation sim(wall_world(0.0), stall_config(), true);
  const std::vector<TruthState> in = drive(sim, 100, 0.5);
  ASSERT_TRUE(in.back().wedged);
  const double stalled_x = in.back().pose.x;
  const std::vector<TruthState> back = drive(sim, 20, -0.3);
  EXPECT_LT(back.back().pose.x, stalled_x - 0.3) << "it backs away";
  EXPECT_FALSE(back.back().in_contact);
  EXPECT_FALSE(back.back().wedged);
  EXPECT_NEAR(back.back().speed, -0.3, 1e-9);
  // Turning away in place is free too once it is clear of the wall.
  const std::vector<TruthState> turn = drive(sim, 10, 0.0, 1.0);
  EXPECT_GT(turn.back().pose.theta, 0.5);
  EXPECT_FALSE(turn.back().in_contact);
}

TEST(Stall, RobotCommandedIntoAGapNarrowerThanItselfStopsAtTheEntranceAndStays) {
  for (const double heading : {0.0, 0.15}) {  // straight in, and at an angle
    const double gap = 0.4 - 0.02;
    Simulation sim(gap_world(gap, heading), stall_config(), true);
    const std::vector<TruthState> run = drive(sim, 200, 0.5);
    const int hit = first_contact(run);
    ASSERT_GT(hit, 0) << "heading " << heading;
    for (std::size_t t = static_cast<std::size_t>(hit); t < run.size(); ++t) {
      EXPECT_TRUE(same_pose(run[t].pose, run[static_cast<std::size_t>(hit)].pose)) << "heading " << heading << " tick " << t;
      EXPECT_TRUE(run[t].wedged) << "heading " << heading << " tick " << t;
    }
    const Box body = robot_box(run.back().pose, 0.4);
    double nearest = 1e9;
    for (const Box& b : sim.world().obstacles) {
      EXPECT_EQ(box_penetration(body, b), 0.0);
      nearest = std::min(nearest, box_distance(body, b));
    }
    EXPECT_LT(nearest, 0.006) << "it stopped touching the gap's sides (heading " << heading << ")";
    // The gap's front faces are at x = 9.75: its front corners reach them, no farther.
    double front = -1e9;
    for (const Vec2& c : box_corners(body)) front = std::max(front, c.x());
    EXPECT_LE(front, 9.75 + 0.02) << "heading " << heading;
    EXPECT_GT(front, 9.75 - 0.02) << "heading " << heading;
  }
  // 2 cm wider than the robot: it passes.
  Simulation sim(gap_world(0.42), stall_config(), true);
  const std::vector<TruthState> run = drive(sim, 200, 0.5);
  EXPECT_GT(run.back().pose.x, 12.0);
  EXPECT_EQ(first_contact(run), -1);
}

TEST(Stall, TwoRobotsDrivenHeadOnBothStall) {
  World w;
  w.width = w.height = 20.0;
  w.robots.push_back({"robot_1", {8.0, 10.0, 0.0}});
  w.robots.push_back({"robot_2", {9.0, 10.0, kPi}});
  Simulation sim(w, stall_config(), true);
  std::vector<double> gaps;
  for (int t = 0; t < 50; ++t) {
    sim.command(0, {0.5, 0.0}, sim.tick());
    sim.command(1, {0.5, 0.0}, sim.tick());
    sim.step();
    gaps.push_back(sim.truth(1).pose.x - sim.truth(0).pose.x);
    ASSERT_GE(gaps.back(), 0.4) << "tick " << t;
  }
  for (std::size_t i = 0; i < 2; ++i) {
    EXPECT_TRUE(sim.truth(i).in_contact);
    EXPECT_TRUE(sim.truth(i).wedged);
    EXPECT_EQ(sim.truth(i).speed, 0.0);
  }
  EXPECT_LT(gaps.back(), 0.4 + 0.011) << "they stop within a substep's move of each other";
  EXPECT_EQ(gaps.back(), gaps[gaps.size() - 20]) << "and stay";
  EXPECT_NEAR(sim.truth(0).pose.x - 8.0, 9.0 - sim.truth(1).pose.x, 1e-12) << "symmetric: neither goes first";
}

TEST(Stall, InFreeSpaceARobotMovesAsInBulletMode) {
  World w;
  w.width = w.height = 20.0;
  w.robots.push_back({"robot_1", {5.0, 5.0, 0.3}});
  Simulation bullet(w, SimConfig{}, true), stall(w, stall_config(), true);
  double worst_position = 0.0, worst_heading = 0.0;
  for (int t = 0; t < 200; ++t) {  // 20 s of curves, accelerations and reversals
    const Velocity v{0.45 * std::cos(0.02 * t), 1.2 * std::sin(0.07 * t)};
    for (Simulation* sim : {&bullet, &stall}) {
      sim->command(0, v, sim->tick());
      sim->step();
    }
    const TruthState b = bullet.truth(0), s = stall.truth(0);
    worst_position = std::max(worst_position, (b.pose.position() - s.pose.position()).norm());
    worst_heading = std::max(worst_heading, std::abs(wrap_angle(b.pose.theta - s.pose.theta)));
    ASSERT_NEAR(b.speed, s.speed, 1e-4) << "tick " << t;
    ASSERT_FALSE(s.in_contact);
  }
  // Bullet integrates the same way in single precision: they differ by its rounding only.
  EXPECT_LT(worst_position, 1e-3);
  EXPECT_LT(worst_heading, 1e-3);
  RecordProperty("worst_position_difference_m", std::to_string(worst_position));
  RecordProperty("worst_heading_difference_rad", std::to_string(worst_heading));
}

/// Random driving (full speed into walls and each other, spinning) of 6 robots in a
/// generated world in stall mode; every robot's pose after every tick.
std::vector<std::vector<Pose2D>> random_stall_run(const World& w, std::uint32_t seed, int* stalls) {
  const RobotBodyConfig body;
  const SimConfig cfg;
  Physics physics(static_boxes(w), w.robots, body, ContactModel::kStall);
  std::vector<Rng> rng;  // per robot id: the same robot drives the same whatever its index
  for (const RobotStart& r : w.robots) rng.emplace_back(derive_seed(seed, r.id.c_str()));
  std::vector<double> v(w.robots.size()), om(w.robots.size());
  std::vector<std::vector<Pose2D>> out;
  for (int t = 0; t < 400; ++t) {
    if (t % 15 == 0)
      for (std::size_t i = 0; i < v.size(); ++i) {
        v[i] = rng[i].uniform() < 0.8 ? body.max_linear : -body.max_linear;
        om[i] = rng[i].uniform() < 0.5 ? rng[i].uniform(-body.max_angular, body.max_angular) : 0.0;
      }
    for (std::size_t i = 0; i < v.size(); ++i) physics.set_drive(i, v[i], om[i]);
    physics.step(cfg.clock.tick_s, cfg.clock.physics_substeps);
    out.emplace_back();
    physics.poses(out.back());
    for (std::size_t i = 0; i < v.size(); ++i) *stalls += physics.in_contact(i) ? 1 : 0;
  }
  return out;
}

TEST(Stall, DeterministicOrderIndependentAndNeverOverlapping) {
  const RobotBodyConfig body;
  int total_stalls = 0;
  for (std::uint32_t seed = 1; seed <= 4; ++seed) {
    GeneratorConfig g;
    g.seed = seed;
    g.obstacle_coverage = 0.15;
    g.robots = 6;
    g.spacing_robot_robot_m = 0.6;  // start close: robots meet robots
    const World w = generate_world(g);
    World reversed = w;
    std::reverse(reversed.robots.begin(), reversed.robots.end());
    int stalls = 0, stalls_again = 0, stalls_reversed = 0;
    const auto a = random_stall_run(w, seed, &stalls), b = random_stall_run(w, seed, &stalls_again);
    const auto r = random_stall_run(reversed, seed, &stalls_reversed);
    const std::vector<Box> statics = static_boxes(w);
    const std::size_t n = w.robots.size();
    for (std::size_t t = 0; t < a.size(); ++t)
      for (std::size_t i = 0; i < n; ++i) {
        ASSERT_TRUE(same_pose(a[t][i], b[t][i])) << w.name << " tick " << t << " robot " << i;
        ASSERT_TRUE(same_pose(a[t][i], r[t][n - 1 - i])) << w.name << " tick " << t << " robot " << i
                                                           << ": the robots' order changed the run";
        ASSERT_EQ(worst_penetration(statics, a[t], body.size_m), 0.0) << w.name << " tick " << t;
      }
    EXPECT_EQ(stalls, stalls_again);
    EXPECT_EQ(stalls, stalls_reversed);
    total_stalls += stalls;
  }
  EXPECT_GT(total_stalls, 500) << "the runs must actually stall";
}

}  // namespace
}  // namespace usar::sim
