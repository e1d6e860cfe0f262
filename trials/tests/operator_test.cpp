#include "trials/core/operator_model.h"

#include <gtest/gtest.h>

#include <cmath>
#include <map>
#include <set>

namespace usar::trials {
namespace {

using namespace bridge;

OperatorView view(double t, std::vector<RobotView> robots) {
  OperatorView v;
  v.now = SimTime::from_seconds(t);
  v.robots = std::move(robots);
  return v;
}

template <class T>
int count(const std::vector<OperatorCommand>& cs) {
  int n = 0;
  for (const auto& c : cs) n += std::holds_alternative<T>(c) ? 1 : 0;
  return n;
}

TEST(SimulatedOperator, TeleoperationSendsWaypointsToAFrontierAfterTheReactionDelay) {
  OperatorProfile p;
  p.policy = Policy::kTeleoperated;
  p.reaction_delay_s = 2.0;
  SimulatedOperator op(p, {"robot_1", "robot_2"});
  RobotView r{"robot_1", Pose2D{5, 5, 0}, {}, true};
  auto first = op.decide(view(0, {r, {"robot_2", Pose2D{15, 15, 0}, {}, true}}));
  ASSERT_EQ(count<SelectCommand>(first), 1) << "attends a robot first";
  EXPECT_EQ(count<WaypointCommand>(first), 0) << "needs time to take in the view";
  auto later = op.decide(view(2.5, {r, {"robot_2", Pose2D{15, 15, 0}, {}, true}}));
  ASSERT_GT(count<WaypointCommand>(later), 0);
  for (const auto& c : later) {
    const auto* w = std::get_if<WaypointCommand>(&c);
    if (!w) continue;
    EXPECT_EQ(w->h.robot_id, "robot_1");
    EXPECT_EQ(w->points.size(), 1u) << "one click per waypoint";
    EXPECT_LT((w->points[0] - Vec2(5, 5)).norm(), 8.0);
  }
}

TEST(SimulatedOperator, RespectsTheInteractionCeiling) {
  OperatorProfile p;
  p.policy = Policy::kTeleoperated;
  p.max_interactions_per_minute = 4;
  p.reaction_delay_s = 0;
  p.dwell_s = 0.5;
  SimulatedOperator op(p, {"robot_1", "robot_2", "robot_3"});
  int total = 0;
  for (int i = 0; i < 60; ++i) {
    std::vector<RobotView> robots{{"robot_1", Pose2D{3, 3, 0}, {}, true},
                                  {"robot_2", Pose2D{10, 10, 0}, {}, true},
                                  {"robot_3", Pose2D{17, 17, 0}, {}, true}};
    total += static_cast<int>(op.decide(view(i * 1.0, robots)).size());
  }
  EXPECT_LE(total, 4) << "at most 4 commands in the first minute";
  EXPECT_GE(total, 3);
}

// The trial's end closes the figures however far the operator got before it was stopped: one
// stopped after its look at 39.5 s and one that also looked at 40.0 s give the same neglect for a
// trial that ended at 40 s (security_trials_test once saw 39.5 against 40.0).
TEST(SimulatedOperator, TheLoadFiguresEndAtTheTrialsEndWhereverItsLastLookWas) {
  OperatorProfile p;
  p.policy = Policy::kBlending;
  const std::vector<RobotView> robots{{"robot_1", Pose2D{3, 3, 0}, {}, true}, {"robot_2", Pose2D{10, 10, 0}, {}, true}};
  SimulatedOperator behind(p, {"robot_1", "robot_2"}), at_end(p, {"robot_1", "robot_2"});
  for (SimulatedOperator* op : {&behind, &at_end})
    for (int i = 0; i <= 79; ++i) op->decide(view(i * 0.5, robots));  // looks through 39.5 s
  at_end.decide(view(40.0, robots));
  const SimTime end = SimTime::from_seconds(40.0);
  const OperatorLoadSummary a = behind.activity(end).load, b = at_end.activity(end).load;
  EXPECT_DOUBLE_EQ(a.neglect_max_s, b.neglect_max_s);
  EXPECT_DOUBLE_EQ(a.neglect_mean_s, b.neglect_mean_s);
  // Control: closed at its last look (what the old rule did for it), the operator that was behind
  // has other figures: each robot's open stretch is 0.5 s shorter.
  EXPECT_NE(behind.activity().load.neglect_mean_s, b.neglect_mean_s);
}

// The other end: the system runs on for a tick or two after the trial's end before it is stopped,
// a different number of ticks in each run, and the operator goes on deciding. Its counts as of the
// end are those of an operator stopped at the end (trials_reproducible_test once saw
// operator_commands 41 against 40 and routes 17 against 16).
TEST(SimulatedOperator, ItsCountsAtTheTrialsEndIgnoreLooksAfterIt) {
  OperatorProfile p;
  p.policy = Policy::kTeleoperated;
  p.reaction_delay_s = 0;
  const std::vector<RobotView> robots{{"robot_1", Pose2D{3, 3, 0}, {}, true}, {"robot_2", Pose2D{10, 10, 0}, {}, true}};
  SimulatedOperator stopped(p, {"robot_1", "robot_2"}), ran_on(p, {"robot_1", "robot_2"});
  for (SimulatedOperator* op : {&stopped, &ran_on})
    for (int i = 0; i <= 80; ++i) op->decide(view(i * 0.5, robots));  // looks through 40.0 s
  std::size_t after = 0;
  for (int i = 81; i <= 200; ++i) after += ran_on.decide(view(i * 0.5, robots)).size();
  ASSERT_GT(after, 0u) << "the control needs commands after the end";
  const SimTime end = SimTime::from_seconds(40.0);
  EXPECT_EQ(ran_on.commands_decided(end), stopped.commands_decided(std::nullopt));
  EXPECT_EQ(ran_on.activity(end).routes, stopped.activity().routes);
  EXPECT_EQ(ran_on.activity(end).replans, stopped.activity().replans);
  // Control: without the end, the commands after it count.
  EXPECT_EQ(ran_on.commands_decided(std::nullopt), stopped.commands_decided(std::nullopt) + after);
}

TEST(AsOfHistory, ReadsTheValueOfTheLastRecordAtOrBeforeATime) {
  AsOfHistory<int> h(0, 3);
  EXPECT_EQ(h.as_of(SimTime::from_seconds(5.0)), 0) << "nothing recorded: the initial value";
  h.record(SimTime::from_seconds(1.0), 10);
  h.record(SimTime::from_seconds(2.0), 20);
  h.record(SimTime::from_seconds(2.0), 21);  // the same time: replaced
  EXPECT_EQ(h.as_of(SimTime::from_seconds(0.5)), 0);
  EXPECT_EQ(h.as_of(SimTime::from_seconds(1.5)), 10);
  EXPECT_EQ(h.as_of(SimTime::from_seconds(2.0)), 21);
  h.record(SimTime::from_seconds(3.0), 30);
  h.record(SimTime::from_seconds(4.0), 40);  // 1.0 s is trimmed
  EXPECT_EQ(h.as_of(SimTime::from_seconds(1.5)), 21) << "before the oldest kept: the oldest kept";
  EXPECT_EQ(h.latest(), 40);
}

template <class T>
const T* first(const std::vector<OperatorCommand>& cs) {
  for (const auto& c : cs)
    if (auto* x = std::get_if<T>(&c)) return x;
  return nullptr;
}

// The scripted world of issue 22: robot_2 is stuck against a wall; the blending
// operator notices the alert after its reaction delay, takes the robot over,
// backs it out with the joystick, routes it clear through space it has seen,
// and hands it back to the blend once the route is done.
TEST(SimulatedOperator, BlendingAnswersAStuckAlertInAScriptedWorld) {
  OperatorProfile p;
  p.policy = Policy::kBlending;
  p.reaction_delay_s = 1.0;
  p.escape_reverse_s = 1.0;
  SimulatedOperator op(p, {"robot_1", "robot_2"});
  std::vector<RobotView> robots{{"robot_1", Pose2D{5, 5, 0}, {}, true}, {"robot_2", Pose2D{12, 12, 0}, {}, true}};
  auto v = view(0, robots);
  for (double y = 10.0; y <= 14.0; y += 0.1) v.obstacles.push_back(Vec2(12.3, y));  // the wall it faces
  // robot_2 drove up to the wall from x = 9 (the operator saw it on the map).
  for (int i = 0; i <= 10; ++i) {
    v.now = SimTime::from_seconds(0.4 * i);
    v.robots[1].pose = Pose2D{9.0 + 0.3 * i, 12, 0};
    op.decide(v);  // attends robot_1 by default
  }
  EXPECT_EQ(op.attended(), "robot_1");
  v.now = SimTime::from_seconds(5);
  v.open_alerts = {{7, "robot_2", "stuck", 1, false, {}}, {8, "robot_1", "victim_spotted", 0, false, {}}};
  EXPECT_EQ(count<SelectCommand>(op.decide(v)), 0) << "not noticed yet (reaction delay)";
  v.now = SimTime::from_seconds(6.5);
  ASSERT_EQ(count<SelectCommand>(op.decide(v)), 1);
  EXPECT_EQ(op.attended(), "robot_2") << "the warning beats the info";
  v.now = SimTime::from_seconds(8);
  auto take = op.decide(v);
  const auto* mode = first<ModeCommand>(take);
  ASSERT_NE(mode, nullptr) << "takes the robot over";
  EXPECT_EQ(mode->mode, controller::Mode::kTeleoperated);
  const auto* back = first<JoystickCommand>(take);
  ASSERT_NE(back, nullptr);
  EXPECT_LT(back->forward, 0.0) << "backs it out";
  const auto* ack = first<AlertCommand>(take);
  ASSERT_NE(ack, nullptr);
  EXPECT_EQ(ack->alert_id, 7u);
  EXPECT_EQ(op.activity().stuck_answered, 1u);
  v.now = SimTime::from_seconds(8.5);
  EXPECT_EQ(count<JoystickCommand>(op.decide(v)), 1) << "the joystick is held back";
  v.now = SimTime::from_seconds(9.0);
  auto route = op.decide(v);
  const auto* release = first<JoystickCommand>(route);
  ASSERT_NE(release, nullptr);
  EXPECT_TRUE(release->released);
  ASSERT_GT(count<WaypointCommand>(route), 0) << "an escape route";
  for (const auto& c : route)
    if (auto* w = std::get_if<WaypointCommand>(&c)) {
      EXPECT_EQ(w->h.robot_id, "robot_2");
      EXPECT_LT(w->points[0].x(), 12.0) << "away from the wall, through space it has seen";
    }
  EXPECT_EQ(count<AlertCommand>(route), 0) << "an alert is answered once";
  // Driving the route: attention stays; then, the route done, the robot is handed back.
  v.robots[1].waypoints = {Vec2(11, 12)};
  v.now = SimTime::from_seconds(12);
  EXPECT_EQ(count<ModeCommand>(op.decide(v)), 0);
  EXPECT_EQ(op.attended(), "robot_2");
  v.robots[1].waypoints.clear();
  v.now = SimTime::from_seconds(14);
  auto hand = op.decide(v);
  const auto* again = first<ModeCommand>(hand);
  ASSERT_NE(again, nullptr) << "hands it back";
  EXPECT_EQ(again->mode, controller::Mode::kWeighted);
}

TEST(SimulatedOperator, BlendingMakesRobotsBolderInAClutteredWorldAndCarefulAfterRepeatedStucks) {
  OperatorProfile p;
  p.policy = Policy::kBlending;
  p.reaction_delay_s = 0;
  p.dense_min_explored_m2 = 1.0;
  p.max_interactions_per_minute = 100;
  SimulatedOperator op(p, {"robot_1"});
  std::vector<RobotView> robots{{"robot_1", Pose2D{5, 5, 0}, {}, true}};
  auto v = view(0, robots);
  // A cluttered view: obstacle cells all over what the camera sweeps.
  for (double x = 5.5; x < 8.0; x += 0.4)
    for (double y = 3.5; y < 6.5; y += 0.4) v.obstacles.push_back(Vec2(x, y));
  std::map<std::string, double> set;
  for (double t : {0.0, 1.0}) {
    v.now = SimTime::from_seconds(t);
    for (const auto& c : op.decide(v))
      if (auto* b = std::get_if<BehaviourCommand>(&c)) set[b->schema + "." + b->param] = b->value;
  }
  EXPECT_GE(op.grid().obstacle_fraction_explored(), p.dense_fraction);
  EXPECT_GE(op.grid().explored_cells() * 0.04, p.dense_min_explored_m2);
  EXPECT_DOUBLE_EQ(set.at("avoid_static_obstacles.gain"), p.dense_avoid_gain);
  EXPECT_DOUBLE_EQ(set.at("avoid_static_obstacles.influence"), p.dense_avoid_influence_m);
  EXPECT_DOUBLE_EQ(set.at("noise.gain"), p.dense_noise_gain);
  // Three stuck alerts within five minutes: the avoid gain goes up.
  double gain = 0;
  for (int k = 0; k < 3; ++k) {
    v.now = SimTime::from_seconds(10 + 40 * k);
    v.open_alerts = {{100u + k, "robot_1", "stuck", 1, false, {}}};
    for (int step = 0; step < 60; ++step) {
      for (const auto& c : op.decide(v))
        if (auto* b = std::get_if<BehaviourCommand>(&c)) gain = b->value;
      v.now = v.now + SimTime::from_seconds(0.5);
      if (step == 1) v.robots[0].pose = Pose2D{4.5 - 0.5 * k, 5, 0};  // backed out: the escape worked
    }
    v.open_alerts.clear();
  }
  EXPECT_EQ(op.activity().stuck_answered, 3u);
  EXPECT_EQ(op.activity().stuck_alerts_seen, 3u);
  EXPECT_EQ(op.activity().freed, 3u) << "each time the robot moved 0.5 m after the alert";
  EXPECT_GT(op.activity().median_free_s, 0.0);
  EXPECT_LT(op.activity().median_free_s, 2.0);
  EXPECT_DOUBLE_EQ(gain, p.dense_avoid_gain * p.careful_gain_factor);
}

TEST(SimulatedOperator, BlendingGuidesARobotThatFindsNothingNew) {
  OperatorProfile p;
  p.policy = Policy::kBlending;
  p.reaction_delay_s = 0;
  p.guide_idle_s = 10;
  SimulatedOperator op(p, {"robot_1"});
  int routes = 0;
  for (int i = 0; i <= 60; ++i) {
    // Turning on the spot in the same place: after one turn, nothing new.
    auto v = view(i * 0.5, {{"robot_1", Pose2D{5, 5, 0.3 * i}, {}, true}});
    routes += count<WaypointCommand>(op.decide(v));
  }
  EXPECT_GT(routes, 0);
  EXPECT_EQ(op.activity().guidance_routes, 1u) << "at most one guidance per guide_period_s";
}

TEST(SimulatedOperator, LabelsWhatItCanTellApartWithinThreeMetres) {
  OperatorProfile p;
  p.policy = Policy::kBlending;
  p.reaction_delay_s = 0;
  SimulatedOperator op(p, {"robot_1"});
  RobotView r{"robot_1", Pose2D{5, 5, 0}, {}, true};
  auto v = view(0, {r});
  op.decide(v);
  v = view(1, {r});
  v.victims = {{1, Vec2(7, 5), VictimLabel::kUnknown}, {2, Vec2(5, 9), VictimLabel::kUnknown}};
  v.attended_blobs = {Blob{BlobColour::kGreen, 0.0, 2.0, 0.1, 0.1}, Blob{BlobColour::kAmbiguous, kPi / 2, 4.0, 0.1, 0.1}};
  auto out = op.decide(v);
  ASSERT_EQ(count<LabelCommand>(out), 1);
  for (const auto& c : out)
    if (auto* l = std::get_if<LabelCommand>(&c)) {
      EXPECT_EQ(l->victim_id, 1u);
      EXPECT_EQ(l->label, VictimLabel::kReal);
    }
  EXPECT_EQ(count<LabelCommand>(op.decide(v)), 0) << "labelled once";
}

TEST(SimulatedOperator, IsDeterministicForASeed) {
  auto run = [](std::uint64_t seed) {
    OperatorProfile p;
    p.policy = Policy::kTeleoperated;
    p.seed = seed;
    p.reaction_delay_s = 0;
    SimulatedOperator op(p, {"robot_1"});
    std::vector<double> xs;
    for (int i = 0; i < 5; ++i)
      for (const auto& c : op.decide(view(i, {{"robot_1", Pose2D{5, 5, 0}, {}, true}})))
        if (auto* w = std::get_if<WaypointCommand>(&c)) xs.push_back(w->points[0].x());
    return xs;
  };
  EXPECT_EQ(run(4), run(4));
  EXPECT_NE(run(4), run(5)) << "click imprecision depends on the seed";
}

// Issue 22: however the world looks, a teleoperating operator never clicks a
// waypoint on or against an obstacle it has seen (routes keep the clearance,
// and a click that lands next to an obstacle is made again).
// With destinations from the nearest frontier (the default) and from the whole map.
class TeleoperationDestinations : public ::testing::TestWithParam<bool> {};

TEST_P(TeleoperationDestinations, NeverCommandsAWaypointIntoASeenObstacle) {
  Rng world(99);
  int checked = 0;
  for (int trial = 0; trial < 30; ++trial) {
    OperatorProfile p;
    p.policy = Policy::kTeleoperated;
    p.region_destinations = GetParam();
    p.reaction_delay_s = 0;
    p.max_interactions_per_minute = 600;
    p.seed = static_cast<std::uint64_t>(trial + 1);
    p.click_sd_m = 0.3;  // a clumsy hand makes the property harder to keep
    SimulatedOperator op(p, {"robot_1"});
    std::vector<Vec2> obstacles;
    for (int k = 0; k < 60; ++k) {
      const Vec2 c(world.uniform(1, 19), world.uniform(1, 19));
      if ((c - Vec2(10, 10)).norm() < 1.5) continue;
      for (double dx = -0.24; dx <= 0.24; dx += 0.06)
        for (double dy = -0.24; dy <= 0.24; dy += 0.06) obstacles.push_back(c + Vec2(dx, dy));
    }
    Pose2D pose{10, 10, 0};
    for (int i = 0; i < 80; ++i) {
      OperatorView v = view(i * 0.5, {{"robot_1", pose, {}, true}});
      v.obstacles = obstacles;
      for (const auto& c : op.decide(v)) {
        const auto* w = std::get_if<WaypointCommand>(&c);
        if (w == nullptr || w->action != WaypointAction::kAdd) continue;
        for (const Vec2& pt : w->points) {
          ++checked;
          EXPECT_FALSE(op.grid().near_obstacle(pt, 0.0)) << "trial " << trial << ": waypoint (" << pt.x() << ", "
                                                         << pt.y() << ") on a seen obstacle";
          if ((pt - pose.position()).norm() > p.inflation_m + 2 * p.grid_cell_m) {
            EXPECT_FALSE(op.grid().near_obstacle(pt, 0.2)) << "trial " << trial << ": waypoint against an obstacle";
          }
        }
        pose = Pose2D{w->points.back().x(), w->points.back().y(), pose.theta + 0.7};  // the robot gets there
      }
    }
  }
  EXPECT_GT(checked, 100);
}

INSTANTIATE_TEST_SUITE_P(NearestAndWholeMap, TeleoperationDestinations, ::testing::Bool());

// A robot that turns on the spot at four points 1 m apart (searching a disc of 3 m around
// each): while unsearched space lies within 3 m of it (the first point) it is left alone; once
// its neighbourhood is searched out (the third point: the three discs cover 3 m around it),
// with guide_searched_out blending guides it at once towards unsearched space; without (the
// control), not before guide_idle_s.
int guidance_of_a_searched_out_robot(bool guide_searched_out, std::uint64_t* routes_counted) {
  OperatorProfile p;
  p.policy = Policy::kBlending;
  p.reaction_delay_s = 0;
  p.guide_idle_s = 3600;
  p.guide_searched_out = guide_searched_out;
  p.region_destinations = true;
  SimulatedOperator op(p, {"robot_1"});
  int routes = 0;
  double t = 0;
  const Vec2 spins[4] = {{9, 10}, {11, 10}, {10, 9}, {10, 11}};
  for (int s = 0; s < 4; ++s)
    for (int k = 0; k < 14; ++k, t += 0.5)
      for (const auto& c : op.decide(view(t, {{"robot_1", Pose2D{spins[s].x(), spins[s].y(), 0.5 * k}, {}, true}})))
        if (const auto* w = std::get_if<WaypointCommand>(&c); w && w->action == WaypointAction::kAdd) {
          ++routes;
          EXPECT_GE(s, 2) << "guided with unsearched space within 3 m, at " << spins[s].transpose();
          EXPECT_FALSE(op.grid().unsearched_within(spins[s], p.search_range_m));
          EXPECT_GT((w->points.back() - spins[s]).norm(), 2.0) << "leads out of the searched neighbourhood";
        }
  *routes_counted = op.activity().guidance_routes;
  return routes;
}

// Three teleoperated robots: robot_1 stands still on its route (a waypoint queued, never
// reached, no alert), the other two, each walled in by a ring of seen obstacles, have no
// route anywhere and no waypoints (so by the fewest-waypoints rule they need a route most:
// the operator turns them to look around). With attend_stalled the operator
// turns to robot_1 and frees it (joystick back); without (the control) the two that need
// routes keep its attention and robot_1 is never looked at.
int pulls_on_a_stalled_robot(bool attend_stalled) {
  OperatorProfile p;
  p.policy = Policy::kTeleoperated;
  p.reaction_delay_s = 0.5;
  p.attend_stalled = attend_stalled;
  SimulatedOperator op(p, {"robot_1", "robot_2", "robot_3"});
  std::vector<Vec2> rings;
  for (double a = 0; a < 2 * kPi; a += 0.05) {
    rings.push_back(Vec2(15, 15) + 1.0 * Vec2(std::cos(a), std::sin(a)));
    rings.push_back(Vec2(15, 5) + 1.0 * Vec2(std::cos(a), std::sin(a)));
  }
  int pulls = 0;
  for (int i = 0; i < 120; ++i) {
    auto v = view(i * 0.5, {{"robot_1", Pose2D{5, 5, 0}, {Vec2(8, 5)}, true},
                            {"robot_2", Pose2D{15, 15, 0}, {}, true},
                            {"robot_3", Pose2D{15, 5, 0}, {}, true}});
    v.obstacles = rings;
    for (const auto& c : op.decide(v))
      if (auto* j = std::get_if<JoystickCommand>(&c); j && j->forward < 0 && j->h.robot_id == "robot_1") ++pulls;
  }
  return pulls;
}

TEST(SimulatedOperator, TeleoperationAttendsARobotStandingStillOnItsRoute) {
  EXPECT_GT(pulls_on_a_stalled_robot(true), 0);
  EXPECT_EQ(pulls_on_a_stalled_robot(false), 0) << "control: the robots that need a route win its attention";
}

// A 4 x 4 m room whose only way out is a 1 m gap in its east wall: too narrow for the full
// 0.4 m clearance on the 0.2 m grid, wide enough for 0.34 m. With squeeze_inflation_m the
// teleoperator routes the robot through it; without (the control) no waypoint leads out.
int waypoints_past_a_tight_gap(double squeeze) {
  OperatorProfile p;
  p.policy = Policy::kTeleoperated;
  p.reaction_delay_s = 0;
  p.max_interactions_per_minute = 600;
  p.squeeze_inflation_m = squeeze;
  SimulatedOperator op(p, {"robot_1"});
  std::vector<Vec2> walls;
  for (double t = 3.0; t <= 7.0; t += 0.05) {
    walls.push_back({t, 8.0});
    walls.push_back({t, 12.0});
    walls.push_back({3.0, 8.0 + (t - 3.0)});
    const double y = 8.0 + (t - 3.0);
    if (y < 9.5 || y > 10.5) walls.push_back({7.0, y});
  }
  int past = 0;
  for (int i = 0; i < 60; ++i) {
    const double heading = i < 14 ? 0.5 * i : 0.0;  // looks around the room, then through the gap
    OperatorView v = view(i * 0.5, {{"robot_1", Pose2D{5.5, 10, heading}, {}, true}});
    v.obstacles = walls;
    for (const auto& c : op.decide(v))
      if (const auto* w = std::get_if<WaypointCommand>(&c); w && w->action == WaypointAction::kAdd)
        for (const Vec2& pt : w->points) {
          EXPECT_FALSE(op.grid().near_obstacle(pt, 0.0)) << "a waypoint on a seen obstacle at " << pt.transpose();
          if (pt.x() > 7.3) ++past;
        }
  }
  return past;
}

TEST(SimulatedOperator, TeleoperationSqueezesThroughATightGapWhenNothingElseIsLeft) {
  EXPECT_GT(waypoints_past_a_tight_gap(0.34), 0);
  EXPECT_EQ(waypoints_past_a_tight_gap(0.0), 0) << "control: the full clearance does not pass the gap";
}

TEST(SimulatedOperator, BlendingGuidesARobotWhoseNeighbourhoodIsSearchedOut) {
  std::uint64_t guided = 0;
  EXPECT_GT(guidance_of_a_searched_out_robot(true, &guided), 0);
  EXPECT_EQ(guided, 1u);
  EXPECT_EQ(guidance_of_a_searched_out_robot(false, &guided), 0) << "control: only after guide_idle_s";
  EXPECT_EQ(guided, 0u);
}

// A blending robot creeping along (0.03 m a look: its camera adds a sliver of searched area at
// most looks, so the "nothing new" rule never fires) in a world the operator can judge. With
// guide_open_worlds, in an open world (no obstacles) it is guided, after guide_idle_s, along a
// route through seen-free space to unsearched space more than 2 m away; the controls: the same
// robot with the option off, in a cluttered world (a corridor 1.2 m wide
// between walls: more than dense_fraction of the searched cells are obstacles), and a robot driving 0.3 m a look (it keeps finding new
// ground) are never guided. Returns the waypoints clicked.
struct CreepRun {
  int waypoints = 0;
  std::uint64_t guided = 0;
  double first_at_s = -1;
};
CreepRun creeping_robot(bool guide_open_worlds, bool cluttered, double step_m) {
  OperatorProfile p;
  p.policy = Policy::kBlending;
  p.reaction_delay_s = 0;
  p.guide_idle_s = 10;
  p.guide_period_s = 600;
  p.dense_min_explored_m2 = 5;
  p.guide_open_worlds = guide_open_worlds;
  SimulatedOperator op(p, {"robot_1"});
  std::vector<Vec2> posts;
  if (cluttered)
    for (double x = 1.0; x < 12; x += 0.1) {
      posts.push_back(Vec2(x, 9.4));
      posts.push_back(Vec2(x, 10.6));
    }
  CreepRun run;
  for (int i = 0; i < 60; ++i) {
    const Pose2D pose{2.0 + step_m * i, 10.0, 0.0};
    auto v = view(i * 0.5, {{"robot_1", pose, {}, true}});
    v.obstacles = posts;
    for (const auto& c : op.decide(v))
      if (const auto* w = std::get_if<WaypointCommand>(&c); w && w->action == WaypointAction::kAdd) {
        if (run.first_at_s < 0) run.first_at_s = i * 0.5;
        ++run.waypoints;
        EXPECT_FALSE(op.grid().near_obstacle(w->points.back(), 0.0));
        EXPECT_GT((w->points.back() - pose.position()).norm(), 1.5) << "leads away from the searched stretch";
      }
  }
  run.guided = op.activity().guidance_routes;
  return run;
}

// A blending robot guided (it found nothing new for guide_idle_s) that never gets anywhere: its
// route stays queued. With guide_timeout_s the operator takes the route back (one clear) once
// that long has passed since it sent it, and not before; the control (0: never) leaves it queued.
int clears_of_an_unfinished_guidance_route(double guide_timeout_s, double* cleared_after_s) {
  OperatorProfile p;
  p.policy = Policy::kBlending;
  p.reaction_delay_s = 0;
  p.guide_idle_s = 10;
  p.guide_period_s = 600;
  p.guide_timeout_s = guide_timeout_s;
  SimulatedOperator op(p, {"robot_1"});
  std::vector<Vec2> queued;
  double sent_at = -1;
  int clears = 0;
  for (int i = 0; i <= 240; ++i) {
    const double t = i * 0.5;
    for (const auto& c : op.decide(view(t, {{"robot_1", Pose2D{5, 5, 0.3 * i}, queued, true}}))) {
      const auto* w = std::get_if<WaypointCommand>(&c);
      if (w == nullptr) continue;
      if (w->action == WaypointAction::kAdd) {
        if (sent_at < 0) sent_at = t;
        queued.insert(queued.end(), w->points.begin(), w->points.end());
      } else if (w->action == WaypointAction::kClear) {
        ++clears;
        *cleared_after_s = t - sent_at;
        queued.clear();
      }
    }
  }
  EXPECT_GE(sent_at, 10.0) << "guided after guide_idle_s";
  return clears;
}

TEST(SimulatedOperator, BlendingTakesBackAGuidanceRouteTheRobotDoesNotFinish) {
  double after = -1;
  EXPECT_EQ(clears_of_an_unfinished_guidance_route(30, &after), 1);
  EXPECT_GE(after, 30.0);
  EXPECT_LT(after, 31.0);
  EXPECT_EQ(clears_of_an_unfinished_guidance_route(0, &after), 0) << "control: never taken back";
}

TEST(SimulatedOperator, BlendingGuidesALowYieldRobotInAnOpenWorld) {
  const CreepRun open = creeping_robot(true, false, 0.03);
  EXPECT_GT(open.waypoints, 0);
  EXPECT_EQ(open.guided, 1u) << "at most one guidance per guide_period_s";
  EXPECT_GE(open.first_at_s, 10.0) << "not before guide_idle_s of watching";
  EXPECT_EQ(creeping_robot(false, false, 0.03).waypoints, 0) << "control: the option off";
  EXPECT_EQ(creeping_robot(true, true, 0.03).waypoints, 0) << "control: a cluttered world relies on the alerts";
  EXPECT_EQ(creeping_robot(true, false, 0.3).waypoints, 0) << "control: a robot finding new ground is left alone";
}

}  // namespace
}  // namespace usar::trials

namespace usar::trials {
namespace {

// A robot wedged beyond what a route fixes: after two escapes in a row that
// did not move it, the operator leaves it alone for give_up_s and sees to the
// others, even while its stuck alerts keep coming.
TEST(SimulatedOperator, GivesUpOnAWedgedRobotForAWhile) {
  OperatorProfile p;
  p.policy = Policy::kTeleoperated;
  p.reaction_delay_s = 0.5;
  p.give_up_s = 60;
  SimulatedOperator op(p, {"robot_1", "robot_2"});
  int pulls = 0, pulls_after = 0;
  std::uint64_t alert = 1;
  std::set<std::string> attended;
  for (int i = 0; i < 240; ++i) {
    const double t = i * 0.5;
    auto v = view(t, {{"robot_1", Pose2D{5, 5, 0}, {Vec2(6, 5)}, true}, {"robot_2", Pose2D{15, 15, 0}, {}, true}});
    if (i % 10 == 0) ++alert;  // the stuck alert is raised again and again
    v.open_alerts = {{alert, "robot_1", "stuck", 1, false, {}}};
    for (const auto& c : op.decide(v))
      if (auto* j = std::get_if<JoystickCommand>(&c); j && j->forward < 0 && j->h.robot_id == "robot_1") {
        ++pulls;
        if (t > 60) ++pulls_after;
      }
    attended.insert(op.attended());
  }
  EXPECT_GE(pulls, 2);
  EXPECT_TRUE(attended.count("robot_2")) << "sees to the other robot";
  // Two escapes (each a pull and its hold), then nothing for give_up_s.
  EXPECT_EQ(pulls, 6) << "escapes at about 1, 21 and, after 60 s alone, 102 s";
  EXPECT_EQ(pulls_after, 2);
}

}  // namespace
}  // namespace usar::trials
