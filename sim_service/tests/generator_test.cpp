// The chapter-5 environment generator (thesis 5.3.2, 5.4): property tests over
// 100 seeds per coverage level check every spacing rule, the coverage, the
// voids' shape and openings, and that every robot starts free.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "sim_service/core/box_geometry.h"
#include "sim_service/core/generator.h"
#include "sim_service/core/physics.h"
#include "sim_service/core/ray_caster.h"

namespace usar::sim {
namespace {

constexpr double kEps = 1e-9;

/// Every problem of world `w` against the rules of `g`, as readable lines.
std::vector<std::string> violations(const World& w, const GeneratorConfig& g) {
  std::vector<std::string> out;
  auto fail = [&](const std::string& what) { out.push_back(w.name + ": " + what); };
  const double s = g.obstacle_size_m;

  if (std::abs(w.obstacle_coverage() - g.obstacle_coverage) > g.coverage_tolerance)
    fail("coverage " + std::to_string(w.obstacle_coverage()) + " vs target " + std::to_string(g.obstacle_coverage));

  for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
    const Box& a = w.obstacles[i];
    if (a.x - s / 2 < -kEps || a.y - s / 2 < -kEps || a.x + s / 2 > w.width + kEps || a.y + s / 2 > w.height + kEps)
      fail("obstacle " + std::to_string(i) + " sticks out of the arena");
    for (std::size_t j = i + 1; j < w.obstacles.size(); ++j) {
      const Box& b = w.obstacles[j];
      if (std::hypot(a.x - b.x, a.y - b.y) < g.spacing_obstacle_obstacle_m - kEps)
        fail("obstacles " + std::to_string(i) + " and " + std::to_string(j) + " closer than obstacle-obstacle spacing");
    }
  }

  const std::vector<int> wall = wall_membership(w);
  int void_obstacles = 0;
  for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
    if (wall[i] >= 0) {
      ++void_obstacles;
      continue;
    }
    for (std::size_t v = 0; v < w.voids.size(); ++v)
      if (void_footprint(w.voids[v], s).distance({w.obstacles[i].x, w.obstacles[i].y}) < g.spacing_obstacle_void_m - kEps)
        fail("single obstacle " + std::to_string(i) + " closer than obstacle-void spacing to void " + std::to_string(v));
  }

  if (static_cast<int>(w.voids.size()) > g.max_voids) fail("more voids than max_voids");
  int expected_wall_obstacles = 0;
  for (std::size_t v = 0; v < w.voids.size(); ++v) {
    const Void& vd = w.voids[v];
    const std::string name = "void " + std::to_string(v);
    if (vd.width < g.void_min_m - kEps || vd.width > g.void_max_m + kEps || vd.height < g.void_min_m - kEps ||
        vd.height > g.void_max_m + kEps)
      fail(name + " has a side outside void_min_m .. void_max_m");
    const Aabb fp = void_footprint(vd, s);
    if (fp.x0 < -kEps || fp.y0 < -kEps || fp.x1 > w.width + kEps || fp.y1 > w.height + kEps)
      fail(name + " is not inside the arena");
    for (std::size_t u = v + 1; u < w.voids.size(); ++u) {
      const Aabb other = void_footprint(w.voids[u], s);
      if (fp.x0 < other.x1 - kEps && other.x0 < fp.x1 - kEps && fp.y0 < other.y1 - kEps && other.y0 < fp.y1 - kEps)
        fail(name + " overlaps void " + std::to_string(u));
    }
    const int openings = static_cast<int>(vd.openings.size());
    if (openings < 1 || openings > 3) fail(name + " has " + std::to_string(openings) + " openings");
    // Walk the wall: corners are always there; every other slot holds an
    // obstacle unless it lies in an opening, and openings are separate runs.
    auto has_obstacle = [&](double x, double y) {
      for (std::size_t i = 0; i < w.obstacles.size(); ++i)
        if (wall[i] == static_cast<int>(v) && std::abs(w.obstacles[i].x - x) < 1e-6 && std::abs(w.obstacles[i].y - y) < 1e-6)
          return true;
      return false;
    };
    const int kw = static_cast<int>(std::lround(vd.width / s)), kh = static_cast<int>(std::lround(vd.height / s));
    const double yb = vd.y - s / 2, yt = vd.y + vd.height + s / 2, xl = vd.x - s / 2, xr = vd.x + vd.width + s / 2;
    for (const Vec2& c : {Vec2(xl, yb), Vec2(xr, yb), Vec2(xl, yt), Vec2(xr, yt)})
      if (!has_obstacle(c.x(), c.y())) fail(name + " misses a corner");
    int runs = 0, missing = 0;
    auto side = [&](int slots, auto position) {
      bool in_gap = false;
      for (int j = 0; j < slots; ++j) {
        const Vec2 p = position(j);
        const bool present = has_obstacle(p.x(), p.y());
        if (!present) {
          ++missing;
          if (!in_gap) ++runs;
          // The gap must be one of the listed openings.
          bool listed = false;
          for (const Opening& o : vd.openings)
            listed = listed || ((p - o.a).norm() + (p - o.b).norm() <= (o.b - o.a).norm() + 1e-6);
          if (!listed) fail(name + " has a gap that is not a listed opening");
        }
        in_gap = !present;
      }
    };
    side(kw, [&](int j) { return Vec2(vd.x + (j + 0.5) * s, yb); });
    side(kw, [&](int j) { return Vec2(vd.x + (j + 0.5) * s, yt); });
    side(kh, [&](int j) { return Vec2(xl, vd.y + (j + 0.5) * s); });
    side(kh, [&](int j) { return Vec2(xr, vd.y + (j + 0.5) * s); });
    if (runs != openings) fail(name + ": " + std::to_string(runs) + " gaps in the wall but " + std::to_string(openings) + " openings listed");
    for (const Opening& o : vd.openings) {
      const double width = (o.b - o.a).norm();
      if (width < s - 1e-6 || width > g.void_opening_max_obstacles * s + 1e-6) fail(name + " has an opening of " + std::to_string(width) + " m");
    }
    expected_wall_obstacles += 2 * (kw + 2) + 2 * kh - missing;
  }
  if (void_obstacles != expected_wall_obstacles) fail("wall obstacles do not add up");

  int real = 0;
  for (std::size_t i = 0; i < w.victims.size(); ++i) {
    const Victim& v = w.victims[i];
    real += v.real ? 1 : 0;
    if (v.position.x() < 0 || v.position.y() < 0 || v.position.x() > w.width || v.position.y() > w.height)
      fail("victim outside the arena");
    for (const Box& o : w.obstacles)
      if ((v.position - Vec2(o.x, o.y)).norm() < g.spacing_victim_obstacle_m - kEps) fail("victim " + std::to_string(i) + " too close to an obstacle");
    for (std::size_t j = i + 1; j < w.victims.size(); ++j)
      if ((v.position - w.victims[j].position).norm() < g.spacing_victim_victim_m - kEps) fail("victims too close");
  }
  if (real != g.real_victims || static_cast<int>(w.victims.size()) - real != g.negative_victims) fail("wrong victim counts");

  if (static_cast<int>(w.robots.size()) != g.robots) fail("wrong robot count");
  const std::vector<Box> statics = static_boxes(w);
  for (std::size_t i = 0; i < w.robots.size(); ++i) {
    const Pose2D& p = w.robots[i].pose;
    for (const Box& o : w.obstacles)
      if ((p.position() - Vec2(o.x, o.y)).norm() < g.spacing_robot_obstacle_m - kEps) fail("robot too close to an obstacle");
    if (std::min({p.x, p.y, w.width - p.x, w.height - p.y}) < g.spacing_robot_obstacle_m - kEps) fail("robot too close to a wall");
    for (std::size_t j = i + 1; j < w.robots.size(); ++j)
      if ((p.position() - w.robots[j].pose.position()).norm() < g.spacing_robot_robot_m - kEps) fail("robots too close");
    // Starts free: its body touches nothing.
    const Box body = robot_box(p, 0.4);
    for (const Box& o : statics)
      if (box_penetration(body, o) > 0.0) fail("robot " + w.robots[i].id + " starts overlapping a box");
  }
  return out;
}

class GeneratorProperties : public ::testing::TestWithParam<double> {};

TEST_P(GeneratorProperties, HundredSeedsMeetEveryRule) {
  const double coverage = GetParam();
  int voids = 0;
  for (std::uint32_t seed = 1; seed <= 100; ++seed) {
    GeneratorConfig g;
    g.seed = seed;
    g.obstacle_coverage = coverage;
    World w;
    ASSERT_NO_THROW(w = generate_world(g)) << "seed " << seed;
    const auto problems = violations(w, g);
    for (const auto& p : problems) ADD_FAILURE() << p;
    ASSERT_TRUE(problems.empty()) << "seed " << seed;
    voids += static_cast<int>(w.voids.size());
    // Every 10th world: the robots also start free in Bullet (no contact, no motion).
    if (seed % 10 == 0) {
      Physics physics(static_boxes(w), w.robots, RobotBodyConfig{});
      std::vector<Pose2D> before, after;
      physics.poses(before);
      physics.step(0.1, 10);
      physics.poses(after);
      for (std::size_t i = 0; i < physics.robot_count(); ++i) {
        EXPECT_FALSE(physics.in_contact(i)) << w.name << " " << w.robots[i].id;
        EXPECT_EQ(after[i].x, before[i].x) << "nothing pushes a free robot";
        EXPECT_EQ(after[i].y, before[i].y);
      }
    }
  }
  // Voids take what the coverage allows (thesis 5.3.2): more coverage, more voids.
  EXPECT_GE(voids, static_cast<int>(100 * coverage / 0.05 * 3));
}

INSTANTIATE_TEST_SUITE_P(ThesisCoverageLevels, GeneratorProperties, ::testing::Values(0.05, 0.10, 0.15, 0.20),
                         [](const ::testing::TestParamInfo<double>& p) { return "coverage_" + std::to_string(std::lround(p.param * 100)); });

TEST(Generator, SameSeedSameWorldOtherSeedOtherWorld) {
  GeneratorConfig g;
  g.seed = 42;
  const World a = generate_world(g), b = generate_world(g);
  ASSERT_EQ(a.obstacles.size(), b.obstacles.size());
  for (std::size_t i = 0; i < a.obstacles.size(); ++i) {
    EXPECT_EQ(a.obstacles[i].x, b.obstacles[i].x);
    EXPECT_EQ(a.obstacles[i].y, b.obstacles[i].y);
  }
  for (std::size_t i = 0; i < a.robots.size(); ++i) EXPECT_EQ(a.robots[i].pose.theta, b.robots[i].pose.theta);
  g.seed = 43;
  const World c = generate_world(g);
  EXPECT_NE(a.obstacles[0].x, c.obstacles[0].x);
}

TEST(Generator, ImpossibleCoverageIsAClearError) {
  GeneratorConfig g;
  g.obstacle_coverage = 0.45;
  try {
    generate_world(g);
    FAIL() << "45 % coverage cannot meet the spacing rules";
  } catch (const GenerationError& e) {
    const std::string what = e.what();
    EXPECT_NE(what.find("45 %"), std::string::npos) << what;
    EXPECT_NE(what.find("spacing"), std::string::npos) << what;
  }
}

TEST(Generator, NoRoomForRobotsIsAClearError) {
  GeneratorConfig g;
  g.width_m = g.height_m = 3.4;
  g.obstacle_coverage = 0.0;
  g.max_voids = 0;
  g.real_victims = g.negative_victims = 0;
  g.robots = 2;  // 1.4 m from the walls leaves a 0.6 m square: no room for two robots 1 m apart
  try {
    generate_world(g);
    FAIL();
  } catch (const GenerationError& e) {
    EXPECT_NE(std::string(e.what()).find("robots"), std::string::npos) << e.what();
  }
}

TEST(Generator, InvalidInputsAreRefusedByName) {
  GeneratorConfig g;
  g.void_min_m = 2.2;
  g.void_max_m = 2.4;  // no whole number of 0.5 m obstacles in between
  EXPECT_THROW(generate_world(g), GenerationError);
  g = GeneratorConfig{};
  g.void_min_openings = 0;
  EXPECT_THROW(generate_world(g), GenerationError);
}

TEST(Generator, NoVoidsMeansOnlySingleObstacles) {
  GeneratorConfig g;
  g.max_voids = 0;
  g.obstacle_coverage = 0.10;
  const World w = generate_world(g);
  EXPECT_TRUE(w.voids.empty());
  EXPECT_EQ(w.obstacles.size(), 160u);  // 10 % of 400 m^2 in 0.25 m^2 obstacles
  EXPECT_TRUE(violations(w, g).empty());
}

}  // namespace
}  // namespace usar::sim
