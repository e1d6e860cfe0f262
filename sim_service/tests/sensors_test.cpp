// The robots' sensors: laser (victims invisible, robots visible), camera blobs
// (no true colour beyond the identification range), fiducials (line of sight),
// and the fast ray grid against Bullet's ray tests, beam for beam.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "common/core/rng.h"
#include "sim_service/core/box_geometry.h"
#include "sim_service/core/bullet_rays.h"
#include "sim_service/core/coverage.h"
#include "sim_service/core/generator.h"
#include "sim_service/core/grid_rays.h"
#include "sim_service/core/sensors.h"
#include "sim_service/core/simulation.h"

namespace usar::sim {
namespace {

constexpr float kNoHit = std::numeric_limits<float>::infinity();

/// A 30 m x 30 m arena (its walls are out of laser range from its middle) with the given contents.
World open_world() {
  World w;
  w.width = w.height = 30.0;
  return w;
}

/// The exact first hit along a beam, in double precision, by testing every box.
double brute_force(const Vec2& o, const Vec2& d, const std::vector<Box>& boxes, double range) {
  double best = std::numeric_limits<double>::infinity();
  for (const Box& b : boxes) {
    const double t = ray_box_entry(o, d, b, range);
    if (t >= 0.0 && t < best) best = t;
  }
  return best;
}

/// True where a float implementation may legitimately differ from an exact one
/// by more than 1e-4 m: the beam passes within 2e-4 m of a box corner (hit or
/// miss is then decided by rounding), or meets the surface it hits at less
/// than 0.01 rad, where a rounding of the beam's direction moves the hit along
/// the beam by more than 1e-4 m.
bool grazing(const Vec2& o, const Vec2& d, const std::vector<Box>& boxes, double range) {
  for (const Box& b : boxes) {
    if ((Vec2(b.x, b.y) - o).norm() > range + std::hypot(b.width, b.height)) continue;
    for (const Vec2& c : box_corners(b)) {
      const Vec2 v = c - o;
      const double along = v.dot(d);
      if (along >= 0 && along <= range + 1e-3 && std::abs(v.x() * d.y() - v.y() * d.x()) < 2e-4) return true;
    }
    const double t = ray_box_entry(o, d, b, range);
    if (t < 0) continue;
    // Which face was entered: its normal in the box's frame.
    const Vec2 hit = o + t * d;
    const double c = std::cos(b.theta), s = std::sin(b.theta);
    const Vec2 l(c * (hit.x() - b.x) + s * (hit.y() - b.y), -s * (hit.x() - b.x) + c * (hit.y() - b.y));
    const Vec2 n = std::abs(std::abs(l.x()) - b.width / 2) < std::abs(std::abs(l.y()) - b.height / 2) ? Vec2(c, s) : Vec2(-s, c);
    if (std::abs(n.dot(d)) < std::sin(0.01)) return true;
  }
  return false;
}

TEST(Laser, IgnoresVictimsAndSeesRobots) {
  World w = open_world();
  w.victims.push_back({1, 101, {16.0, 15.0}, true});  // 1 m ahead of robot_1
  w.robots.push_back({"robot_1", {15.0, 15.0, 0.0}});
  SimConfig cfg;
  {
    Simulation sim(w, cfg, true);
    Perception p;
    sim.perceive(0, p);
    for (float r : p.laser.ranges) EXPECT_EQ(r, kNoHit) << "the laser must not see the victim";
    ASSERT_EQ(p.blobs.size(), 1u) << "the camera does";
  }
  w.robots.push_back({"robot_2", {17.0, 15.0, 0.0}});  // 2 m ahead: its near face is 1.8 m away
  Simulation sim(w, cfg, true);
  Perception p;
  sim.perceive(0, p);
  const std::size_t centre = p.laser.ranges.size() / 2;
  EXPECT_NEAR(p.laser.ranges[centre], 1.8, 1e-5);
  EXPECT_EQ(p.laser.ranges.front(), kNoHit);
  EXPECT_EQ(p.laser.ranges.back(), kNoHit);
}

TEST(Laser, SeesObstaclesAndWallsAtTheirExactDistance) {
  World w = open_world();
  w.width = w.height = 10.0;
  w.obstacles.push_back({5.0, 7.0, 0.5, 0.5, 0.0});
  w.robots.push_back({"robot_1", {5.0, 5.0, kPi / 2}});  // facing the obstacle, 1.75 m to its face
  Simulation sim(w, SimConfig{}, true);
  Perception p;
  sim.perceive(0, p);
  EXPECT_NEAR(p.laser.ranges[180], 1.75, 1e-5);
  EXPECT_NEAR(p.laser.ranges[0], 5.0, 1e-5);    // beam 0 points right (east): the wall at x = 10
  EXPECT_NEAR(p.laser.ranges[360], 5.0, 1e-5);  // beam 360 points left (west): the wall at x = 0
}

TEST(Laser, GaussianNoiseIsOptionalAndSeeded) {
  World w = open_world();
  w.width = w.height = 10.0;
  w.robots.push_back({"robot_1", {5.0, 5.0, 0.0}});
  SimConfig cfg;
  cfg.laser.fov_deg = 360;
  Perception exact, noisy, again;
  Simulation(w, cfg, true).perceive(0, exact);
  cfg.laser.noise_sd_m = 0.02;
  Simulation(w, cfg, true).perceive(0, noisy);
  Simulation(w, cfg, true).perceive(0, again);
  double sum = 0, sum2 = 0;
  for (std::size_t k = 0; k < exact.laser.ranges.size(); ++k) {
    const double e = noisy.laser.ranges[k] - exact.laser.ranges[k];
    sum += e;
    sum2 += e * e;
    EXPECT_EQ(noisy.laser.ranges[k], again.laser.ranges[k]) << "same seed, same noise";
  }
  const double n = static_cast<double>(exact.laser.ranges.size());
  EXPECT_NEAR(sum / n, 0.0, 0.005);
  EXPECT_NEAR(std::sqrt(sum2 / n), 0.02, 0.005);
}

TEST(Camera, NeverReportsATrueColourBeyondTheIdentificationRange) {
  // Property: over random worlds and random poses, a victim's blob shows its
  // true colour exactly when the victim is within identify_range_m.
  SimConfig cfg;
  int true_colour = 0, ambiguous = 0;
  for (std::uint32_t seed = 1; seed <= 10; ++seed) {
    GeneratorConfig g;
    g.seed = seed;
    g.obstacle_coverage = 0.05 * (1 + seed % 4);
    g.real_victims = 20;
    g.negative_victims = 20;
    World w = generate_world(g);
    Rng rng(seed);
    const std::vector<Box> statics = static_boxes(w);
    for (int k = 0; k < 200; ++k) {
      Pose2D pose{rng.uniform(0.5, w.width - 0.5), rng.uniform(0.5, w.height - 0.5), rng.uniform(-kPi, kPi)};
      bool blocked = false;
      for (const Box& b : statics) blocked = blocked || point_in_box(pose.position(), b, 0.3);
      if (blocked) continue;
      World posed = w;
      posed.robots = {{"robot_1", pose}};
      Sensors sensors(posed, cfg, seed % 2 == 0);
      sensors.set_robots({pose});
      std::vector<Blob> blobs;
      sensors.camera(0, blobs);
      for (const Blob& b : blobs) {
        ASSERT_NE(b.colour, BlobColour::kRed) << "no other robot in this world";
        // The victim this blob is: the one at its bearing and range.
        const Victim* match = nullptr;
        for (const Victim& v : w.victims)
          if (std::abs(pose.distance_to(v.position) - b.range) < 1e-9 && std::abs(pose.bearing_to(v.position) - b.bearing) < 1e-9)
            match = &v;
        ASSERT_NE(match, nullptr);
        const double d = pose.distance_to(match->position);
        if (d > cfg.camera.identify_range_m) {
          EXPECT_EQ(b.colour, BlobColour::kAmbiguous) << "victim " << match->id << " at " << d << " m";
          ++ambiguous;
        } else {
          EXPECT_EQ(b.colour, match->real ? BlobColour::kGreen : BlobColour::kBlue);
          ++true_colour;
        }
      }
    }
  }
  EXPECT_GT(true_colour, 100);  // both branches were exercised many times
  EXPECT_GT(ambiguous, 100);
}

TEST(Camera, SeesOtherRobotsAsRedAndObstaclesOcclude) {
  World w = open_world();
  w.robots.push_back({"robot_1", {10.0, 10.0, 0.0}});
  w.robots.push_back({"robot_2", {14.0, 10.5, 0.0}});
  w.victims.push_back({1, 101, {13.0, 9.0}, true});
  w.obstacles.push_back({12.0, 9.333, 0.5, 0.5, 0.0});  // between robot_1 and the victim
  for (const bool occluded : {true, false}) {
    Simulation sim(w, SimConfig{}, occluded);
    Perception p;
    sim.perceive(0, p);
    int red = 0, victims = 0;
    for (const Blob& b : p.blobs) (b.colour == BlobColour::kRed ? red : victims)++;
    EXPECT_EQ(red, 1);
    EXPECT_EQ(victims, occluded ? 0 : 1) << "camera_occluded_by_obstacles = " << occluded;
    // Obstacles never produce blobs.
    EXPECT_EQ(p.blobs.size(), static_cast<std::size_t>(red + victims));
  }
}

TEST(Fiducials, NeedALineOfSight) {
  World w = open_world();
  w.robots.push_back({"robot_1", {10.0, 10.0, 0.0}});
  w.victims.push_back({1, 101, {11.5, 10.0}, true});
  for (const bool wall : {false, true}) {
    World v = w;
    if (wall) v.obstacles.push_back({10.75, 10.0, 0.5, 0.5, 0.0});
    // Even when the camera sees through obstacles, the beacon reader does not.
    Simulation sim(v, SimConfig{}, false);
    Perception p;
    sim.perceive(0, p);
    ASSERT_EQ(p.fiducials.size(), wall ? 0u : 1u);
    if (!wall) {
      EXPECT_EQ(p.fiducials[0].id, 101u);
      EXPECT_NEAR(p.fiducials[0].range, 1.5, 1e-9);
    }
  }
}

TEST(Fiducials, EveryReadingHasALineOfSightAndIsInRange) {
  SimConfig cfg;
  int readings = 0;
  for (std::uint32_t seed = 1; seed <= 8; ++seed) {
    GeneratorConfig g;
    g.seed = seed;
    g.obstacle_coverage = 0.20;
    g.real_victims = 30;
    g.negative_victims = 10;
    g.robots = 30;
    g.spacing_robot_obstacle_m = 0.6;
    World w = generate_world(g);
    Simulation sim(w, cfg, true);
    for (std::size_t i = 0; i < sim.robot_count(); ++i) {
      Perception p;
      sim.perceive(i, p);
      for (const FiducialReading& f : p.fiducials) {
        const Victim* v = nullptr;
        for (const Victim& c : w.victims)
          if (c.fiducial_id == f.id) v = &c;
        ASSERT_NE(v, nullptr);
        EXPECT_LE(f.range, cfg.fiducial.range_m);
        for (const Box& b : w.obstacles) EXPECT_FALSE(segment_hits_box(p.pose.position(), v->position, b));
        ++readings;
      }
    }
  }
  EXPECT_GT(readings, 20);
}

TEST(FastRays, AgreeWithBulletRayTestsBeamForBeamOnGeneratedWorlds) {
  const BeamPattern beams{-kPi / 2, kPi / 360, 361, 8.0};
  long total = 0, graze = 0, compared_hits = 0;
  double worst = 0.0;
  for (const double coverage : {0.05, 0.10, 0.15, 0.20}) {
    for (std::uint32_t seed = 1; seed <= 3; ++seed) {
      GeneratorConfig g;
      g.seed = seed;
      g.obstacle_coverage = coverage;
      g.robots = 12;
      g.spacing_robot_obstacle_m = 0.8;
      const World w = generate_world(g);
      const std::vector<Box> statics = static_boxes(w);
      GridRays grid(statics, 0.4);
      BulletRays bullet(statics, 0.4);
      std::vector<Pose2D> robots;
      for (const auto& r : w.robots) robots.push_back(r.pose);
      grid.set_robots(robots);
      bullet.set_robots(robots);
      std::vector<Box> everything = statics;
      for (const Pose2D& r : robots) everything.push_back(robot_box(r, 0.4));
      Rng rng(seed * 7919 + static_cast<std::uint32_t>(coverage * 100));
      std::vector<float> a(361), b(361);
      for (int k = 0; k < 60; ++k) {
        // Half the scans from the robots themselves, half from random free points.
        int self = -1;
        Pose2D pose;
        if (k % 2 == 0) {
          self = k / 2 % static_cast<int>(robots.size());
          pose = robots[static_cast<std::size_t>(self)];
        } else {
          pose = {rng.uniform(0.3, w.width - 0.3), rng.uniform(0.3, w.height - 0.3), rng.uniform(-kPi, kPi)};
          bool inside = false;
          for (const Box& box : everything) inside = inside || point_in_box(pose.position(), box);
          if (inside) continue;
        }
        grid.scan(pose, beams, self, a.data());
        bullet.scan(pose, beams, self, b.data());
        std::vector<Box> visible = statics;
        for (std::size_t r = 0; r < robots.size(); ++r)
          if (static_cast<int>(r) != self) visible.push_back(robot_box(robots[r], 0.4));
        for (int i = 0; i < 361; ++i) {
          ++total;
          const double angle = pose.theta + beams.angle_min + beams.increment * i;
          const Vec2 d(std::cos(angle), std::sin(angle));
          // The grid is exact: it equals a double-precision test of every box.
          const double exact = brute_force(pose.position(), d, visible, beams.range);
          if (std::isfinite(exact)) {
            ASSERT_NEAR(a[i], exact, 1e-5) << "grid vs exact, beam " << i;
          } else {
            ASSERT_EQ(a[i], kNoHit) << "grid vs exact, beam " << i;
          }
          const bool ha = std::isfinite(a[i]), hb = std::isfinite(b[i]);
          if (ha == hb && (!ha || std::abs(a[i] - b[i]) <= 1e-4)) {
            if (ha) {
              ++compared_hits;
              worst = std::max(worst, static_cast<double>(std::abs(a[i] - b[i])));
            }
            continue;
          }
          // Bullet computes in float: only grazing beams may differ.
          ASSERT_TRUE(grazing(pose.position(), d, visible, beams.range))
              << w.name << " pose (" << pose.x << ", " << pose.y << ", " << pose.theta << ") beam " << i << ": grid "
              << a[i] << " m, Bullet " << b[i] << " m";
          ++graze;
        }
      }
    }
  }
  EXPECT_GT(compared_hits, 100000);
  EXPECT_LT(static_cast<double>(graze), 1e-3 * static_cast<double>(total)) << graze << " grazing beams of " << total;
  RecordProperty("beams", std::to_string(total));
  RecordProperty("grazing", std::to_string(graze));
  RecordProperty("worst_difference_m", std::to_string(worst));
}

TEST(FastRays, LineOfSightAgreesWithBullet) {
  GeneratorConfig g;
  g.obstacle_coverage = 0.20;
  const World w = generate_world(g);
  const std::vector<Box> statics = static_boxes(w);
  GridRays grid(statics, 0.4);
  BulletRays bullet(statics, 0.4);
  Rng rng(3);
  int blocked = 0, disagreements = 0;
  for (int k = 0; k < 20000; ++k) {
    const Vec2 a(rng.uniform(0, w.width), rng.uniform(0, w.height));
    const Vec2 b = a + Vec2(rng.uniform(-6, 6), rng.uniform(-6, 6));
    bool exact = true;
    for (const Box& box : statics) exact = exact && !segment_hits_box(a, b, box);
    const bool fast = grid.line_of_sight(a, b);
    EXPECT_EQ(fast, exact) << "grid vs exact";
    if (fast != bullet.line_of_sight(a, b)) ++disagreements;
    blocked += exact ? 0 : 1;
  }
  EXPECT_GT(blocked, 5000);
  EXPECT_LE(disagreements, 10) << "Bullet's float rounding may flip a segment that grazes a corner";
  RecordProperty("blocked", std::to_string(blocked));
  RecordProperty("bullet_disagreements", std::to_string(disagreements));
}

TEST(FastRays, HandleRotatedBoxesAndFullCircleScans) {
  World w = open_world();
  w.obstacles.push_back({13.0, 15.0, 1.0, 0.3, 0.7});
  w.obstacles.push_back({15.0, 18.0, 2.0, 0.5, -0.3});
  w.obstacles.push_back({17.5, 14.0, 0.5, 0.5, kPi / 4});
  const std::vector<Box> statics = static_boxes(w);
  GridRays grid(statics, 0.4);
  BulletRays bullet(statics, 0.4);
  const std::vector<Pose2D> robots{{15.0, 12.5, 0.4}};
  grid.set_robots(robots);
  bullet.set_robots(robots);
  std::vector<Box> visible = statics;
  visible.push_back(robot_box(robots[0], 0.4));
  const BeamPattern beams{-kPi, 2 * kPi / 720, 721, 8.0};
  std::vector<float> a(721), b(721);
  for (const Pose2D& pose : {Pose2D{15.0, 15.0, 0.0}, Pose2D{15.0, 15.0, 2.5}, Pose2D{14.1, 16.2, -1.0}}) {
    grid.scan(pose, beams, -1, a.data());
    bullet.scan(pose, beams, -1, b.data());
    int hits = 0;
    for (int i = 0; i < 721; ++i) {
      const double angle = pose.theta + beams.angle_min + beams.increment * i;
      const Vec2 d(std::cos(angle), std::sin(angle));
      const double exact = brute_force(pose.position(), d, visible, beams.range);
      if (std::isfinite(exact)) {
        EXPECT_NEAR(a[i], exact, 1e-5);
        ++hits;
      } else {
        EXPECT_EQ(a[i], kNoHit);
      }
      if (!grazing(pose.position(), d, visible, beams.range)) {
        EXPECT_EQ(std::isfinite(a[i]), std::isfinite(b[i]));
        if (std::isfinite(a[i])) {
          EXPECT_NEAR(a[i], b[i], 1e-4);
        }
      }
    }
    EXPECT_GT(hits, 100);
  }
}

}  // namespace
}  // namespace usar::sim
