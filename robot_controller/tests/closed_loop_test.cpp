// Closed-loop tests of the whole controller core against a kinematic toy world
// (robot_controller/tests/toy_world.h): no DDS, no physics engine; 10 Hz ticks
// of simulated time.
#include <gtest/gtest.h>

#include <cmath>

#include "robot_controller/core/controller.h"
#include "robot_controller/tests/toy_world.h"

namespace usar::controller {
namespace {

constexpr double kTick = 0.1;
constexpr double kRobotSize = 0.4;

ControllerConfig config_for(Mode mode, double room_w, double room_h) {
  ControllerConfig c;
  c.mediator.mode = mode;
  c.map.width_m = room_w;
  c.map.height_m = room_h;
  return c;
}

struct Loop {
  toy::World world;
  toy::Plant plant;
  RobotController controller;
  Perception perception;
  Tick tick = 0;

  Loop(toy::World w, Pose2D start, const ControllerConfig& cfg)
      : world(std::move(w)), controller("robot_1", cfg) {
    plant.pose = start;
  }
  const TickOutput& step() {
    world.perceive(plant.pose, tick, perception);
    const TickOutput& out = controller.tick(perception);
    plant.step(out.command, kTick);
    ++tick;
    return out;
  }
  SimTime now() const { return SimTime::from_ms(static_cast<std::int64_t>(tick) * 100); }
};

TEST(ClosedLoop, ExploreNeverTouchesAWallInTenMinutesInAnOpenRoom) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    ControllerConfig cfg = config_for(Mode::kAutonomous, 8.0, 6.0);
    cfg.seed = seed;
    Loop run(toy::World(8.0, 6.0), Pose2D{4.0, 3.0, 0.3}, cfg);
    double min_clearance = 1e9, travelled = 0.0;
    int touching = 0;
    Vec2 last = run.plant.pose.position();
    for (int k = 0; k < 6000; ++k) {  // 10 simulated minutes
      const TickOutput& out = run.step();
      ASSERT_TRUE(out.stop_reason.empty()) << out.stop_reason;
      if (run.world.touches(run.plant.pose, kRobotSize)) ++touching;
      min_clearance = std::min(min_clearance, run.world.centre_clearance(run.plant.pose.position()));
      travelled += (run.plant.pose.position() - last).norm();
      last = run.plant.pose.position();
    }
    EXPECT_EQ(touching, 0) << "seed " << seed << ": the robot touched a wall in " << touching << " ticks";
    // It explored, rather than hiding in the middle: it moved and it searched the room.
    EXPECT_GT(travelled, 60.0) << "seed " << seed;
    const double searched_m2 = static_cast<double>(run.controller.search_map()->searched_cells()) *
                               std::pow(cfg.explore.search_cell_m, 2);
    EXPECT_GT(searched_m2, 0.8 * 8.0 * 6.0) << "seed " << seed;
    std::printf("seed %llu: min centre clearance %.3f m, travelled %.1f m, searched %.1f m2\n",
                static_cast<unsigned long long>(seed), min_clearance, travelled, searched_m2);
  }
}

TEST(ClosedLoop, ExploreAvoidsObstaclesInAClutteredRoom) {
  toy::World w(10.0, 8.0);
  for (const auto& b : {toy::Box{3.0, 2.0, 3.5, 2.5}, toy::Box{6.0, 5.0, 6.5, 5.5}, toy::Box{7.0, 1.5, 7.5, 2.0},
                        toy::Box{2.0, 5.5, 2.5, 6.0}, toy::Box{5.0, 3.5, 5.5, 4.0}})
    w.add_box(b);
  ControllerConfig cfg = config_for(Mode::kAutonomous, 10.0, 8.0);
  Loop run(w, Pose2D{1.5, 1.5, 0.5}, cfg);
  int touching = 0;
  for (int k = 0; k < 3000; ++k) {
    run.step();
    if (run.world.touches(run.plant.pose, kRobotSize)) ++touching;
  }
  EXPECT_EQ(touching, 0);
}

TEST(ClosedLoop, ReachesThreeQueuedWaypointsWithinTwelveCentimetres) {
  for (Mode mode : {Mode::kTeleoperated, Mode::kWeighted}) {
    ControllerConfig cfg = config_for(mode, 8.0, 6.0);
    Loop run(toy::World(8.0, 6.0), Pose2D{1.0, 1.0, 0.0}, cfg);
    const std::vector<Vec2> points{{6.0, 1.5}, {6.5, 4.5}, {2.0, 4.0}};
    WaypointInput add;
    add.points = points;
    ASSERT_TRUE(run.controller.waypoints(add, run.now()).accepted);
    std::vector<double> closest(points.size(), 1e9);
    std::size_t reached = 0;
    for (int k = 0; k < 1500 && reached < points.size(); ++k) {
      run.step();
      const std::size_t queued = run.controller.waypoint_queue().size();
      const std::size_t current = points.size() - queued;
      for (std::size_t i = reached; i < points.size(); ++i)
        closest[i] = std::min(closest[i], (run.plant.pose.position() - points[i]).norm());
      reached = current;
    }
    ASSERT_EQ(reached, points.size()) << mode_name(mode) << ": only " << reached << " of 3 waypoints reached";
    for (std::size_t i = 0; i < points.size(); ++i)
      EXPECT_LE(closest[i], 0.12) << mode_name(mode) << " waypoint " << i;
    EXPECT_EQ(run.controller.waypoint_queue().reached(), 3u);
  }
}

TEST(ClosedLoop, ApproachesAnObjectOfInterestAndClassifiesItAtOneMetre) {
  for (bool real : {true, false}) {
    toy::World w(10.0, 8.0);
    w.add_victim({{7.5, 4.0}, real, 7});
    ControllerConfig cfg = config_for(Mode::kAutonomous, 10.0, 8.0);
    Loop run(w, Pose2D{2.0, 4.0, 0.0}, cfg);  // the victim is 5.5 m straight ahead: an object of interest
    bool approached = false;
    const TrackedVictim* v = nullptr;
    for (int k = 0; k < 600; ++k) {
      const TickOutput& out = run.step();
      if (out.fsm_state == FsmState::kApproach) {
        approached = true;
        EXPECT_EQ(out.behaviour, "approach");
        EXPECT_EQ(out.goal.kind, GoalKind::kObjectOfInterest);
      }
      const auto& tracked = run.controller.victims().tracked();
      if (!tracked.empty() && tracked.front().classified != VictimClass::kUnknown) {
        v = &tracked.front();
        break;
      }
      // Beyond 1 m the robot must not know what it is, although the camera shows colours within 3 m.
      if (!tracked.empty()) {
        EXPECT_EQ(tracked.front().classified, VictimClass::kUnknown);
      }
    }
    ASSERT_TRUE(approached);
    ASSERT_NE(v, nullptr) << "the object of interest was never classified";
    EXPECT_EQ(v->classified, real ? VictimClass::kReal : VictimClass::kNegative);
    EXPECT_LE(v->classified_range, 1.0);
    EXPECT_GT(v->classified_range, 0.85);  // classified as soon as it came within 1 m
    EXPECT_NEAR((v->position - Vec2(7.5, 4.0)).norm(), 0.0, 0.05);
    // Back to explore, and never approached again.
    for (int k = 0; k < 50; ++k) EXPECT_EQ(run.step().fsm_state, FsmState::kExplore);
  }
}

TEST(ClosedLoop, AnOperatorLabelMeansTheRobotNeverApproaches) {
  toy::World w(10.0, 8.0);
  w.add_victim({{7.5, 4.0}, true, 7});
  ControllerConfig cfg = config_for(Mode::kAutonomous, 10.0, 8.0);
  Loop run(w, Pose2D{2.0, 4.0, 0.0}, cfg);
  run.controller.registry({3, {7.45, 4.02}, VictimClass::kReal});  // labelled by the operator before the robot saw it
  for (int k = 0; k < 300; ++k) EXPECT_EQ(run.step().fsm_state, FsmState::kExplore) << "tick " << k;
  ASSERT_FALSE(run.controller.victims().tracked().empty());
  EXPECT_EQ(run.controller.victims().tracked().front().registry_id, 3u);
}

}  // namespace
}  // namespace usar::controller
