#include "trials/core/planner.h"

#include <gtest/gtest.h>

namespace usar::trials {
namespace {

TEST(OperatorGrid, PlansAroundKnownObstaclesWithClearance) {
  OperatorGrid g(10, 10, 0.2);
  for (double y = 0; y < 8; y += 0.1) g.mark_obstacle({5.0, y});  // a wall with a gap at the top
  g.inflate(0.3);
  const Vec2 from(2, 2), to(8, 2);
  const auto path = g.path_to(from, [&](int x, int y) { return (g.centre(x, y) - to).norm() < 0.2; });
  ASSERT_FALSE(path.empty());
  double top = 0;
  for (const auto& p : path) {
    top = std::max(top, p.y());
    EXPECT_FALSE(std::abs(p.x() - 5.0) < 0.3 && p.y() < 8.3) << "path crosses the wall at " << p.transpose();
  }
  EXPECT_GT(top, 8.0) << "the route goes through the gap";
}

TEST(OperatorGrid, FindsTheNearestFrontier) {
  OperatorGrid g(10, 10, 0.5);
  g.mark_explored({2, 2}, 1.5);
  g.inflate(0.2);
  const auto path = g.path_to_frontier({2, 2});
  ASSERT_FALSE(path.empty());
  const auto [x, y] = g.cell_of(path.back());
  EXPECT_FALSE(g.explored(x, y));
  EXPECT_LT((path.back() - Vec2(2, 2)).norm(), 2.5);
}

TEST(OperatorGrid, RoutesARobotAwayFromAnObstacleItStandsTooCloseTo) {
  // A robot 0.15 m from a wall with a 0.3 m clearance: every neighbouring cell is inflated.
  OperatorGrid g(10, 10, 0.1);
  for (double y = 0; y < 10; y += 0.05) g.mark_obstacle({5.0, y});
  g.mark_explored({5.3, 5}, 1.5);
  g.inflate(0.3);
  const Vec2 from(5.15, 5);
  const auto [sx, sy] = g.cell_of(from);
  ASSERT_TRUE(g.blocked(sx + 1, sy) && g.blocked(sx, sy + 1) && g.blocked(sx, sy - 1));
  const auto path = g.path_to_frontier(from);
  ASSERT_FALSE(path.empty());
  for (const auto& p : path) {
    const auto [x, y] = g.cell_of(p);
    EXPECT_FALSE(g.obstacle(x, y)) << "through the wall at " << p.transpose();
    EXPECT_GT(p.x(), 5.0) << "the wall has no gap";
  }
  // Away from the start the clearance holds again.
  const auto [ex, ey] = g.cell_of(path.back());
  EXPECT_FALSE(g.blocked(ex, ey));
}

TEST(OperatorGrid, NoPathWhenEnclosed) {
  OperatorGrid g(6, 6, 0.2);
  for (double a = 0; a < 6.3; a += 0.02) g.mark_obstacle({3 + std::cos(a), 3 + std::sin(a)});
  g.inflate(0.1);
  EXPECT_TRUE(g.path_to({3, 3}, [&](int x, int y) { return (g.centre(x, y) - Vec2(0.5, 0.5)).norm() < 0.3; }).empty());
}

TEST(OperatorGrid, ClicksOnlyWhereTheRouteMustTurn) {
  OperatorGrid g(10, 10, 0.1);
  g.mark_explored({5, 5}, 10);
  // A wall from (5, 2) to (5, 7): a route from (3, 5) to (7, 5) must pass around its top.
  for (double y = 2.0; y <= 7.0; y += 0.05) g.mark_obstacle({5.0, y});
  g.inflate(0.25);
  const auto path = g.path_to({3, 5}, [&](int x, int y) { return (g.centre(x, y) - Vec2(7, 5)).norm() < 0.1; });
  ASSERT_FALSE(path.empty());
  const auto clicks = g.route_clicks(path, 4.0);
  EXPECT_LE(clicks.size(), 4u) << "a turn at the wall's end, not a click per metre";
  EXPECT_GE(clicks.size(), 2u);
  EXPECT_NEAR((clicks.back() - path.back()).norm(), 0.0, 1e-9) << "ends at the route's end";
  Vec2 from = path.front();
  for (const Vec2& c : clicks) {
    EXPECT_LE((c - from).norm(), 4.0 + 1e-9);
    EXPECT_FALSE(g.near_obstacle(c, 0.2));
    from = c;
  }
  // A straight, clear route of 3 m is one click.
  EXPECT_EQ(g.route_clicks({{1, 1}, {2, 1}, {3, 1}, {4, 1}}, 4.0).size(), 1u);
}


// A corridor along y = 10, searched from x = 2.4 to 15, closed at its west end, with a small
// alcove in its north wall at x = 6-8 (2 x 2 m, unsearched) and, past x = 14 where
// its walls end, open unsearched space.
OperatorGrid corridor_world() {
  OperatorGrid g(20, 20, 0.2);
  for (double x = 1.8; x <= 14.0; x += 0.05) {
    g.mark_obstacle({x, 8.8});
    if (x < 6.0 || x > 8.0) g.mark_obstacle({x, 11.2});
  }
  for (double y = 8.8; y <= 11.2; y += 0.05) g.mark_obstacle({1.8, y});
  for (double y = 11.2; y <= 13.2; y += 0.05) {
    g.mark_obstacle({6.0, y});
    g.mark_obstacle({8.0, y});
  }
  for (double x = 6.0; x <= 8.0; x += 0.05) g.mark_obstacle({x, 13.2});
  for (double x = 2.4; x <= 15.0; x += 0.1) g.mark_explored({x, 10}, 1.0);
  g.inflate(0.4);
  return g;
}

TEST(OperatorGrid, ChoosesTheRegionWorthMostFromTheWholeMapNotTheNearestCell) {
  const OperatorGrid g = corridor_world();
  const Vec2 robot(5, 10);
  // Control: the nearest unsearched cell is the alcove's.
  const auto nearest = g.path_to_frontier(robot, 1.0);
  ASSERT_FALSE(nearest.empty());
  EXPECT_GT(nearest.back().y(), 11.0) << "nearest frontier " << nearest.back().transpose();
  EXPECT_LT(std::abs(nearest.back().x() - 7.0), 1.0);
  // The regions: the alcove (small, near) and the open end (large, far).
  const auto regions = g.frontier_regions(robot, 1.0, 3.0);
  ASSERT_EQ(regions.size(), 2u);
  const FrontierRegion* alcove = nullptr;
  const FrontierRegion* open = nullptr;
  for (const auto& r : regions) (r.path.back().x() < 10 ? alcove : open) = &r;
  ASSERT_TRUE(alcove != nullptr && open != nullptr);
  EXPECT_LE(alcove->unsearched_m2, 2.0 * 2.0) << "bounded by the alcove's known walls";
  EXPECT_GT(open->unsearched_m2, 10.0);
  EXPECT_LT(alcove->route_m, open->route_m);
  EXPECT_GT(open->worth, alcove->worth);
  EXPECT_NEAR(open->worth, open->unsearched_m2 / (open->route_m + open->unsearched_m2 / 6.0), 1e-9);
  // The choice: the open end, along the corridor, through seen-free space only.
  const auto best = g.path_to_best_region(robot, 1.0, 3.0);
  ASSERT_FALSE(best.empty());
  EXPECT_GT(best.back().x(), 13.5);
  for (std::size_t i = 0; i + 1 < best.size(); ++i) {
    const auto [x, y] = g.cell_of(best[i]);
    EXPECT_TRUE(g.explored(x, y) && !g.obstacle(x, y)) << "through unseen or obstacle at " << best[i].transpose();
  }
  // Another robot already headed for the open end: the next best region, the alcove.
  const auto other = g.path_to_best_region(robot, 1.0, 3.0, {Vec2(16, 10)});
  ASSERT_FALSE(other.empty());
  EXPECT_GT(other.back().y(), 11.0);
  EXPECT_LT(other.back().x(), 8.0);
}

TEST(OperatorGrid, TellsASearchedOutNeighbourhood) {
  const OperatorGrid g = corridor_world();
  EXPECT_TRUE(g.unsearched_within({5, 10}, 3.0)) << "the alcove is 1-2 m away";
  EXPECT_FALSE(g.unsearched_within({3, 10}, 3.0)) << "the alcove is more than 3.5 m along the corridor";
  EXPECT_TRUE(g.unsearched_within({3, 10}, 5.0));
}

}  // namespace
}  // namespace usar::trials
