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

}  // namespace
}  // namespace usar::trials
