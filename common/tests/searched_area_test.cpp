// The searched-area sweep (common/core/searched_area.h) on known poses and obstacles.
#include "common/core/searched_area.h"

#include <gtest/gtest.h>

#include <cmath>
#include <set>
#include <utility>

#include "common/core/cone_cull.h"
#include "common/core/rng.h"

namespace usar {
namespace {

constexpr double kHalfFov = kPi / 4;  // a 90 degree camera

TEST(SearchedArea, ACameraSweepsItsWedgeWithinRange) {
  SearchedArea a(10, 10, 0.2);
  const std::size_t fresh = a.mark_view({5.0, 5.0, 0.0}, kHalfFov, 3.0);  // looking along +x
  EXPECT_EQ(fresh, a.searched_cells());
  const auto ahead = a.cell_of({7.5, 5.1});
  EXPECT_TRUE(a.searched(ahead.first, ahead.second)) << "2.5 m ahead, on the axis";
  const auto edge = a.cell_of({6.5, 6.3});  // 1.5 m ahead, 1.3 m left: 41 degrees off the axis
  EXPECT_TRUE(a.searched(edge.first, edge.second));
  const auto wide = a.cell_of({5.5, 6.5});  // 72 degrees off the axis
  EXPECT_FALSE(a.searched(wide.first, wide.second)) << "outside the field of view";
  const auto behind = a.cell_of({3.5, 5.1});
  EXPECT_FALSE(a.searched(behind.first, behind.second)) << "behind the camera";
  const auto far = a.cell_of({8.5, 5.1});
  EXPECT_FALSE(a.searched(far.first, far.second)) << "beyond the 3 m range";
  // A quarter disc of 3 m at 0.2 m cells: about pi * 9 / 4 / 0.04 = 177 cells.
  EXPECT_NEAR(static_cast<double>(a.searched_cells()), 177.0, 20.0);
  EXPECT_EQ(a.mark_view({5.0, 5.0, 0.0}, kHalfFov, 3.0), 0u) << "the same look again finds nothing new";
}

TEST(SearchedArea, AKnownObstacleHidesWhatLiesBehindIt) {
  SearchedArea a(10, 10, 0.2);
  for (double y = 4.0; y <= 6.0; y += 0.1) a.mark_obstacle({6.1, y});  // a wall 1.1 m ahead
  a.mark_view({5.0, 5.0, 0.0}, kHalfFov, 3.0);
  const auto wall = a.cell_of({6.1, 5.1});
  EXPECT_TRUE(a.searched(wall.first, wall.second)) << "the wall itself is seen";
  const auto before = a.cell_of({5.7, 5.1});
  EXPECT_TRUE(a.searched(before.first, before.second));
  const auto behind = a.cell_of({7.5, 5.1});
  EXPECT_FALSE(a.searched(behind.first, behind.second)) << "hidden behind the wall";
  // Control: the same cell without the wall is searched.
  SearchedArea open(10, 10, 0.2);
  open.mark_view({5.0, 5.0, 0.0}, kHalfFov, 3.0);
  EXPECT_TRUE(open.searched(behind.first, behind.second));
}

TEST(SearchedArea, ALookIgnoresTheRobotsOwnBodiesAndMarksTheirFootprints) {
  // robot_2 stands 1 m ahead of robot_1; the lasers put its body on the map as obstacle cells.
  const std::vector<Pose2D> robots{{5.0, 5.0, 0.0}, {6.0, 5.0, kPi}};
  std::vector<Vec2> obstacles;
  for (double y = 4.85; y < 5.2; y += 0.1) obstacles.push_back({6.0, y});  // cells within 0.3 m of its centre
  obstacles.push_back({9.0, 9.0});  // a real obstacle, away from both
  SearchedArea a(10, 10, 0.2);
  const auto fresh = a.look(obstacles, robots, kHalfFov, 3.0);
  ASSERT_EQ(fresh.size(), 2u);
  EXPECT_GT(fresh[0], 0u);
  const auto body = a.cell_of({6.0, 5.0});
  EXPECT_FALSE(a.obstacle(body.first, body.second)) << "a robot's body is not an obstacle";
  const auto real = a.cell_of({9.0, 9.0});
  EXPECT_TRUE(a.obstacle(real.first, real.second));
  const auto past = a.cell_of({7.5, 5.1});
  EXPECT_TRUE(a.searched(past.first, past.second)) << "robot_1 sees past robot_2";
  const auto foot = a.cell_of({5.0, 5.15});
  EXPECT_TRUE(a.searched(foot.first, foot.second)) << "where a robot stands is searched";
  EXPECT_EQ(a.searched_obstacle_cells(), 0u);
  // The next look starts from the new obstacles only: the old ones are gone.
  a.look({}, {}, kHalfFov, 3.0);
  EXPECT_FALSE(a.obstacle(real.first, real.second));
}

TEST(SearchedArea, NewCellsAreTakenOnceAndTheSnapshotHoldsThemAll) {
  SearchedArea a(10, 10, 0.2);
  a.mark_searched({1.0, 1.0}, 0.2);
  std::vector<std::uint32_t> first;
  a.take_new(first);
  EXPECT_EQ(first.size(), a.searched_cells());
  EXPECT_FALSE(first.empty());
  a.mark_searched({1.0, 1.0}, 0.2);
  std::vector<std::uint32_t> again;
  a.take_new(again);
  EXPECT_TRUE(again.empty()) << "nothing new";
  a.mark_searched({8.0, 8.0}, 0.2);
  std::vector<std::uint32_t> second, all;
  a.take_new(second);
  a.snapshot(all);
  EXPECT_EQ(all.size(), first.size() + second.size());
  SearchedArea copy(10, 10, 0.2);
  for (std::uint32_t c : all) copy.mark_index(c);
  copy.mark_index(10u * 1000u);  // outside: ignored
  std::vector<std::uint32_t> rebuilt;
  copy.snapshot(rebuilt);
  EXPECT_EQ(rebuilt, all);
}

/// What a camera at `pose` sweeps, by the sweep's definition, cell by cell over the whole grid and
/// without its shortcuts (no wedge pre-test, no skipping of cells searched before).
std::set<std::pair<int, int>> swept_by_definition(const SearchedArea& a, const Pose2D& pose, double half_fov,
                                                  double range) {
  std::set<std::pair<int, int>> swept;
  const Vec2 o = pose.position();
  for (int y = 0; y < static_cast<int>(a.height()); ++y)
    for (int x = 0; x < static_cast<int>(a.width()); ++x) {
      const Vec2 c = a.centre(x, y);
      const double d = (c - o).norm();
      if (d > range) continue;
      if (d > 0.5 * a.cell() && std::fabs(pose.bearing_to(c)) > half_fov) continue;
      bool visible = true;
      const int steps = static_cast<int>(std::ceil(d / (0.5 * a.cell())));
      for (int k = 1; k < steps && visible; ++k) {
        const auto [ix, iy] = a.cell_of(o + (c - o) * (static_cast<double>(k) / steps));
        if ((ix != x || iy != y) && a.obstacle(ix, iy)) visible = false;
      }
      if (visible) swept.insert({x, y});
    }
  return swept;
}

TEST(SearchedArea, TheSweepMarksExactlyTheCellsOfItsDefinition) {
  for (const double half_fov : {kHalfFov, 0.3, 1.5, kPi}) {
    SearchedArea a(12, 10, 0.2);
    Rng rng(7);
    for (int k = 0; k < 150; ++k) a.mark_obstacle({rng.uniform(0.0, 12.0), rng.uniform(0.0, 10.0)});
    std::set<std::pair<int, int>> searched;
    for (int k = 0; k < 40; ++k) {
      const Pose2D pose{rng.uniform(0.1, 11.9), rng.uniform(0.1, 9.9), rng.uniform(-8.0, 8.0)};
      std::size_t expected_fresh = 0;
      for (const auto& cell : swept_by_definition(a, pose, half_fov, 3.0))
        expected_fresh += searched.insert(cell).second ? 1 : 0;
      ASSERT_EQ(a.mark_view(pose, half_fov, 3.0), expected_fresh) << "look " << k << ", half fov " << half_fov;
    }
    EXPECT_EQ(a.searched_cells(), searched.size());
    for (int y = 0; y < static_cast<int>(a.height()); ++y)
      for (int x = 0; x < static_cast<int>(a.width()); ++x)
        ASSERT_EQ(a.searched(x, y), searched.count({x, y}) == 1) << "cell (" << x << ", " << y << ")";
    EXPECT_GT(searched.size(), a.width() * a.height() / 4) << "the looks reach a good part of the arena";
  }
}

TEST(ConeCull, CullsOnlyWhatTheExactWedgeTestLeavesOut) {
  Rng rng(11);
  std::size_t culled = 0, outside = 0;
  for (const double half_fov : {0.0, 0.3, kHalfFov, 1.5, 3.0, kPi}) {
    for (int k = 0; k < 20000; ++k) {
      const Pose2D pose{rng.uniform(-5.0, 5.0), rng.uniform(-5.0, 5.0), rng.uniform(-10.0, 10.0)};
      // Half the points at random, half within a few 1e-7 rad of the wedge's edges.
      const double bearing = k % 2 == 0 ? rng.uniform(-kPi, kPi)
                                        : (k % 4 == 1 ? 1.0 : -1.0) * (half_fov + rng.uniform(-3e-6, 3e-6));
      const double length = rng.uniform(0.01, 4.0);
      const Vec2 p = pose.to_world({length * std::cos(bearing), length * std::sin(bearing)});
      const Vec2 v = p - pose.position();
      const bool exact_outside = std::fabs(pose.bearing_to(p)) > half_fov;
      const bool cull = ConeCull(pose, half_fov).surely_outside(v, v.norm());
      ASSERT_TRUE(!cull || exact_outside) << "culled inside the wedge: half fov " << half_fov << ", bearing " << bearing;
      if (k % 2 == 0) {  // the points at random
        culled += cull ? 1 : 0;
        outside += exact_outside ? 1 : 0;
      }
    }
  }
  EXPECT_GT(culled, outside * 99 / 100) << "of the points at random, it culls nearly all outside the wedge";
}

TEST(SearchedArea, SparseOnALargeArena) {
  // A 200 m arena of 0.2 m cells: a million cells, but only the tiles a look reaches are held.
  SearchedArea a(200, 200, 0.2);
  a.look({{101.0, 100.0}}, {{100.0, 100.0, 0.0}}, kHalfFov, 3.0);
  EXPECT_GT(a.searched_cells(), 100u);
  EXPECT_LT(a.bytes(), 100000u) << "not the dense 1 MB per layer";
}

}  // namespace
}  // namespace usar
