// The behaviour FSM, the searched map and its frontiers, and goal selection.
#include <gtest/gtest.h>

#include <cmath>

#include "robot_controller/core/explore/frontier_explorer.h"
#include "robot_controller/core/explore/search_map.h"
#include "robot_controller/core/fsm.h"
#include "robot_controller/core/goal_selection.h"

namespace usar::controller {
namespace {

SimTime at(double s) { return SimTime::from_seconds(s); }

Blob ooi(double bearing, double range) {
  Blob b;
  b.colour = BlobColour::kAmbiguous;
  b.bearing = bearing;
  b.range = range;
  return b;
}

struct FsmFixture {
  FsmConfig cfg;  // seen within 5 s, lost after 10 s, timeout 20 s, progress 0.25 m
  VictimsSchema victims{PerceptionConfig{}};
  BehaviourFsm fsm{cfg};
};

TEST(Fsm, ExploresUntilAnObjectOfInterestIsSeenThenApproachesIt) {
  FsmFixture f;
  const Pose2D pose{0, 0, 0};
  EXPECT_EQ(f.fsm.step(f.victims, pose, at(0)), FsmEvent::kNone);
  EXPECT_EQ(f.fsm.state(), FsmState::kExplore);
  f.victims.update(pose, {ooi(0.2, 4.0)}, at(1));
  EXPECT_EQ(f.fsm.step(f.victims, pose, at(1)), FsmEvent::kApproachStarted);
  EXPECT_EQ(f.fsm.state(), FsmState::kApproach);
  EXPECT_EQ(f.fsm.target(), f.victims.tracked()[0].id);
}

TEST(Fsm, BackToExploreOnceTheRobotClassifiesItAtOneMetre) {
  FsmFixture f;
  f.victims.update({0, 0, 0}, {ooi(0.0, 4.0)}, at(1));
  f.fsm.step(f.victims, {0, 0, 0}, at(1));
  Blob green = ooi(0.0, 0.95);
  green.colour = BlobColour::kGreen;
  f.victims.update({3.05, 0, 0}, {green}, at(8));
  EXPECT_EQ(f.fsm.step(f.victims, {3.05, 0, 0}, at(8)), FsmEvent::kIdentified);
  EXPECT_EQ(f.fsm.state(), FsmState::kExplore);
  // Identified: never approached again although it is still in view.
  f.victims.update({3.05, 0, 0}, {green}, at(9));
  EXPECT_EQ(f.fsm.step(f.victims, {3.05, 0, 0}, at(9)), FsmEvent::kNone);
  EXPECT_EQ(f.fsm.state(), FsmState::kExplore);
}

TEST(Fsm, BackToExploreWhenTheOperatorLabelsIt) {
  FsmFixture f;
  f.victims.update({0, 0, 0}, {ooi(0.0, 4.0)}, at(1));
  f.fsm.step(f.victims, {0, 0, 0}, at(1));
  f.victims.apply_registry({4, {4.0, 0.0}, VictimClass::kReal});
  EXPECT_EQ(f.fsm.step(f.victims, {1, 0, 0}, at(2)), FsmEvent::kLabelled);
  EXPECT_EQ(f.fsm.state(), FsmState::kExplore);
}

TEST(Fsm, GivesUpAnObjectNotSeenForTooLong) {
  FsmFixture f;
  f.victims.update({0, 0, 0}, {ooi(0.0, 4.0)}, at(1));
  f.fsm.step(f.victims, {0, 0, 0}, at(1));
  for (double t = 1.1; t < 11.0; t += 0.1) {
    ASSERT_EQ(f.fsm.step(f.victims, {0.3 * t, 0, 0}, at(t)), FsmEvent::kNone) << t;  // making progress, but unseen
  }
  EXPECT_EQ(f.fsm.step(f.victims, {3.3, 0, 0}, at(11.2)), FsmEvent::kLost);
  EXPECT_TRUE(f.victims.tracked()[0].given_up);
  // Given up: not approached again even when seen again.
  f.victims.update({0, 0, 0}, {ooi(0.0, 4.0)}, at(12));
  EXPECT_EQ(f.fsm.step(f.victims, {0, 0, 0}, at(12)), FsmEvent::kNone);
  EXPECT_EQ(f.fsm.state(), FsmState::kExplore);
}

TEST(Fsm, GivesUpWithoutProgressAfterTheTimeout) {
  FsmFixture f;
  for (double t = 0; t <= 20.0; t += 0.5) {
    f.victims.update({0, 0, 0}, {ooi(0.0, 4.0)}, at(t));  // in view all the time, but the robot does not get closer
    ASSERT_NE(f.fsm.step(f.victims, {0, 0, 0}, at(t)), FsmEvent::kTimedOut) << t;
  }
  f.victims.update({0, 0, 0}, {ooi(0.0, 4.0)}, at(20.5));
  EXPECT_EQ(f.fsm.step(f.victims, {0, 0, 0}, at(20.5)), FsmEvent::kTimedOut);
  EXPECT_EQ(f.fsm.state(), FsmState::kExplore);
}

TEST(Fsm, IgnoresObjectsSeenLongAgo) {
  FsmFixture f;
  f.victims.update({0, 0, 0}, {ooi(0.0, 4.0)}, at(0));
  f.fsm.reset();
  EXPECT_EQ(f.fsm.step(f.victims, {0, 0, 0}, at(6)), FsmEvent::kNone);  // seen 6 s ago > 5 s
}

// ---- the searched map ----

LaserScan open_scan(double range) {
  LaserScan s;
  s.angle_min = -kPi / 2;
  s.angle_increment = kPi / 360;
  s.range_max = 8.0;
  s.ranges.assign(361, static_cast<float>(range));
  return s;
}

TEST(SearchMap, MarksTheCameraViewWithinThreeMetresAlongClearBeams) {
  SearchMap m(GridGeometry::covering(0, 0, 10, 10, 0.25));
  ObstaclesSchema o;
  const LaserScan scan = open_scan(std::numeric_limits<double>::infinity());
  o.update(scan);
  const Pose2D pose{5.0, 5.0, 0.0};
  m.mark_view(pose, scan, o, kPi / 4, 3.0);
  EXPECT_TRUE(m.searched({6.0, 5.0}));
  EXPECT_TRUE(m.searched({7.8, 5.0}));
  EXPECT_TRUE(m.searched({7.0, 6.5}));   // 35 deg left, 2.5 m
  EXPECT_FALSE(m.searched({8.6, 5.0}));  // beyond 3 m
  EXPECT_FALSE(m.searched({5.0, 7.0}));  // 90 deg: outside the 90 deg camera
  EXPECT_FALSE(m.searched({3.0, 5.0}));  // behind
}

TEST(SearchMap, AWallEndsTheViewAndBlocksItsCell) {
  SearchMap m(GridGeometry::covering(0, 0, 10, 10, 0.25));
  ObstaclesSchema o;
  const LaserScan scan = open_scan(1.5);  // everything 1.5 m away
  o.update(scan);
  m.mark_view({5.0, 5.0, 0.0}, scan, o, kPi / 4, 3.0);
  EXPECT_TRUE(m.searched({6.2, 5.0}));
  EXPECT_FALSE(m.searched({7.0, 5.0}));  // behind the wall
  EXPECT_TRUE(m.blocked({6.45, 5.1}));  // the cell x 6.25..6.5, y 5..5.25 holds the returns at 0..10 deg
  EXPECT_TRUE(m.blocked({5.1, 6.45}));  // returns at any bearing block (here 80..90 deg)
}

TEST(SearchMap, FrontiersAreUnsearchedFreeCellsNextToSearchedOnes) {
  SearchMap m(GridGeometry::covering(0, 0, 10, 10, 0.25));
  ObstaclesSchema o;
  const LaserScan scan = open_scan(std::numeric_limits<double>::infinity());
  o.update(scan);
  m.mark_view({5.0, 5.0, 0.0}, scan, o, kPi / 4, 3.0);
  const GridGeometry& g = m.geometry();
  int frontiers = 0;
  for (std::uint32_t i = 0; i < g.cells(); ++i) {
    if (!m.frontier(i)) continue;
    ++frontiers;
    const Vec2 c = g.centre(i);
    EXPECT_FALSE(m.searched(c));
    EXPECT_LT((c - Vec2(5.0, 5.0)).norm(), 3.6);  // on the edge of what was seen
  }
  EXPECT_GT(frontiers, 20);
  // The arena border is never a frontier.
  EXPECT_FALSE(m.frontier(0));
}

TEST(FrontierExplorer, PicksTheCheapestFrontierAndPrefersWhatLiesAhead) {
  ExploreConfig cfg;
  SearchMap m(GridGeometry::covering(0, 0, 20, 20, 0.25));
  ObstaclesSchema o;
  const LaserScan scan = open_scan(std::numeric_limits<double>::infinity());
  o.update(scan);
  // Two searched patches: one 2.5 m ahead of the robot, one 2 m behind it.
  m.mark_view({10.0, 10.0, 0.0}, scan, o, kPi / 4, 3.0);
  m.mark_view({10.0, 10.0, kPi}, scan, o, kPi / 4, 3.0);
  FrontierExplorer e(cfg);
  const auto goal = e.update(m, {10.0, 10.0, 0.0}, at(0));
  ASSERT_TRUE(goal.has_value());
  EXPECT_GT(goal->x(), 10.0) << "it should go on ahead, not turn around";
  EXPECT_GE((*goal - Vec2(10.0, 10.0)).norm(), cfg.min_goal_distance_m);
  EXPECT_TRUE(m.frontier(static_cast<std::uint32_t>(m.geometry().index_of(*goal))));
}

TEST(FrontierExplorer, BlacklistsAGoalItMakesNoProgressTowards) {
  ExploreConfig cfg;  // 15 s without 0.5 m of progress
  SearchMap m(GridGeometry::covering(0, 0, 20, 20, 0.25));
  ObstaclesSchema o;
  const LaserScan scan = open_scan(std::numeric_limits<double>::infinity());
  o.update(scan);
  m.mark_view({10.0, 10.0, 0.0}, scan, o, kPi / 4, 3.0);
  FrontierExplorer e(cfg);
  const Pose2D stuck{10.0, 10.0, 0.0};
  const auto first = e.update(m, stuck, at(0));
  ASSERT_TRUE(first);
  std::optional<Vec2> goal;
  for (double t = 0.1; t < 14.95; t += 0.1) goal = e.update(m, stuck, at(t));
  EXPECT_EQ(e.blacklisted(), 0u);  // the periodic re-selection keeps the same spot and its progress clock
  goal = e.update(m, stuck, at(15.2));
  EXPECT_EQ(e.blacklisted(), 1u);
  ASSERT_TRUE(goal);
  EXPECT_GT((*goal - *first).norm(), cfg.blacklist_radius_m - 0.2);
  EXPECT_TRUE(m.flags(static_cast<std::uint32_t>(m.geometry().index_of(*first))) & SearchMap::kBlacklisted);
}

TEST(GoalSelection, ObjectOfInterestBeforeWaypointBeforeFrontier) {
  FsmFixture f;
  TeleopConfig tc;
  WaypointManager wp(tc);
  ExploreConfig ec;
  FrontierExplorer explorer(ec);
  SearchMap m(GridGeometry::covering(0, 0, 20, 20, 0.25));
  ObstaclesSchema o;
  const LaserScan scan = open_scan(std::numeric_limits<double>::infinity());
  o.update(scan);
  const Pose2D pose{10.0, 10.0, 0.0};
  m.mark_view(pose, scan, o, kPi / 4, 3.0);
  Goal g = select_goal(f.fsm, f.victims, wp, true, explorer, &m, true, pose, at(0));
  EXPECT_EQ(g.kind, GoalKind::kFrontier);
  EXPECT_TRUE(select_goal(f.fsm, f.victims, wp, true, explorer, &m, false, pose, at(0)).kind == GoalKind::kNone);
  ASSERT_TRUE(wp.add({{3.0, 4.0}}, std::nullopt).accepted);
  g = select_goal(f.fsm, f.victims, wp, true, explorer, &m, true, pose, at(0));
  EXPECT_EQ(g.kind, GoalKind::kWaypoint);
  EXPECT_EQ(g.point, Vec2(3.0, 4.0));
  // Where waypoints do not guide the autonomy (fully autonomous), the frontier stays the goal.
  EXPECT_EQ(select_goal(f.fsm, f.victims, wp, false, explorer, &m, true, pose, at(0)).kind, GoalKind::kFrontier);
  f.victims.update(pose, {ooi(0.0, 4.0)}, at(1));
  f.fsm.step(f.victims, pose, at(1));
  g = select_goal(f.fsm, f.victims, wp, true, explorer, &m, true, pose, at(1));
  EXPECT_EQ(g.kind, GoalKind::kObjectOfInterest);
  EXPECT_NEAR(g.point.x(), 14.0, 1e-9);
  EXPECT_STREQ(goal_kind_name(g.kind), "object_of_interest");
}

}  // namespace
}  // namespace usar::controller
