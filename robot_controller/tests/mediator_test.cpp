// The mediator (thesis 3.4.2, 4.7.5): each mode's formula, the command
// evaluator, override and the emergency stop, with invariant sweeps.
#include <gtest/gtest.h>

#include <cmath>

#include "common/core/rng.h"
#include "robot_controller/core/drive.h"
#include "robot_controller/core/mediator/mediator.h"

namespace usar::controller {
namespace {

constexpr double kEps = 1e-9;

LaserScan scan(std::initializer_list<std::pair<int, float>> returns) {
  LaserScan s;
  s.angle_min = -kPi / 2;
  s.angle_increment = kPi / 360;
  s.range_max = 8.0;
  s.ranges.assign(361, std::numeric_limits<float>::infinity());
  for (const auto& [i, r] : returns) s.ranges[static_cast<std::size_t>(i)] = r;
  return s;
}

struct Scene {
  ObstaclesSchema obstacles;
  EvaluationScene scene;
  explicit Scene(const LaserScan& s, std::optional<Vec2> interest = std::nullopt) {
    obstacles.update(s);
    scene.pose = {0, 0, 0};
    scene.obstacles = &obstacles;
    scene.object_of_interest = interest;
  }
};

bool same(const ActionVector& a, const ActionVector& b) {
  return std::abs(a.x() - b.x()) < 1e-9 && std::abs(a.y() - b.y()) < 1e-9;
}

MediatorInputs inputs(Mode mode, ActionVector autonomy, ActionVector joystick, double w = 0.5) {
  MediatorInputs in;
  in.mode = mode;
  in.autonomy_weight = w;
  in.autonomy = autonomy;
  in.joystick = joystick;
  in.joystick_active = !joystick.is_zero();
  return in;
}

// ---- the five modes ----

TEST(Modes, AutonomousExecutesTheAutonomyAlone) {
  Mediator m(MediatorConfig{}, DriveConfig{});
  Scene s(scan({}));
  const ActionVector a = ActionVector::polar(30, 0.3), j = ActionVector::polar(30, -1.0);
  const auto& out = m.step(inputs(Mode::kAutonomous, a, j), s.scene);
  EXPECT_TRUE(same(out.blended, a));
  EXPECT_NEAR(out.command.linear, to_velocity(a, DriveConfig{}).linear, kEps);
}

TEST(Modes, TeleoperatedExecutesTheOperatorAloneAndStandsStillWithoutInput) {
  Mediator m(MediatorConfig{}, DriveConfig{});
  Scene s(scan({}));
  const ActionVector a = ActionVector::polar(30, 0.3), j = ActionVector::polar(20, -0.4);
  MediatorInputs in = inputs(Mode::kTeleoperated, a, j);
  in.waypoint = ActionVector::polar(10, 0.2);
  in.waypoint_active = true;
  EXPECT_TRUE(same(m.step(in, s.scene).blended, j + in.waypoint));
  const auto& idle = m.step(inputs(Mode::kTeleoperated, a, {}), s.scene);
  EXPECT_TRUE(idle.blended.is_zero());
  EXPECT_EQ(idle.command.linear, 0.0);
  EXPECT_EQ(idle.command.angular, 0.0);
}

TEST(Modes, WeightedSumsTheEvaluatedSourcesByTheSlider) {
  Mediator m(MediatorConfig{}, DriveConfig{});
  Scene s(scan({}));
  const ActionVector a = ActionVector::polar(30, 0.3), j = ActionVector::polar(20, -0.4);
  for (double w : {0.0, 0.25, 0.5, 0.8, 1.0}) {
    const auto& out = m.step(inputs(Mode::kWeighted, a, j, w), s.scene);
    EXPECT_TRUE(same(out.blended, a.scaled(w) + j.scaled(1 - w))) << w;
  }
}

TEST(Modes, WeightedWithAnIdleOperatorIsTheAutonomyAloneOrTheLiteralFormula) {
  Scene s(scan({}));
  const ActionVector a = ActionVector::polar(30, 0.3);
  Mediator full(MediatorConfig{}, DriveConfig{});
  EXPECT_TRUE(same(full.step(inputs(Mode::kWeighted, a, {}, 0.3), s.scene).blended, a));
  MediatorConfig literal;
  literal.idle_operator_full_autonomy = false;
  Mediator thesis(literal, DriveConfig{});
  EXPECT_TRUE(same(thesis.step(inputs(Mode::kWeighted, a, {}, 0.3), s.scene).blended, a.scaled(0.3)));
}

TEST(Modes, BehaviourSwitchingAndWeightingRunTheAutonomyAndIgnoreTheJoystick) {
  Mediator m(MediatorConfig{}, DriveConfig{});
  Scene s(scan({}));
  const ActionVector a = ActionVector::polar(30, 0.3), j = ActionVector::polar(20, -0.4);
  for (Mode mode : {Mode::kBehaviourSwitching, Mode::kBehaviourWeighting})
    EXPECT_TRUE(same(m.step(inputs(mode, a, j), s.scene).blended, a)) << mode_name(mode);
  EXPECT_FALSE(mode_policy(Mode::kBehaviourSwitching).runs_fsm);
  EXPECT_TRUE(mode_policy(Mode::kBehaviourWeighting).runs_fsm);
  EXPECT_FALSE(mode_policy(Mode::kAutonomous).accepts_behaviour_edits);
  EXPECT_TRUE(mode_policy(Mode::kBehaviourWeighting).accepts_behaviour_edits);
}

// ---- invariant sweeps ----

TEST(Sweep, WeightOneIsTheAutonomyAloneAndZeroTheOperatorAlone) {
  Rng rng(5);
  for (int k = 0; k < 500; ++k) {
    // Random scenes, sources and obstacles, evaluator on.
    LaserScan sc = scan({});
    for (int b = 0; b < 361; b += 1 + static_cast<int>(rng.below(40)))
      sc.ranges[static_cast<std::size_t>(b)] = static_cast<float>(rng.uniform(0.2, 3.0));
    Scene s(sc, rng.uniform() < 0.5 ? std::optional<Vec2>(Vec2(rng.uniform(-4, 4), rng.uniform(-4, 4))) : std::nullopt);
    const ActionVector a = ActionVector::polar(rng.uniform(0, 80), rng.uniform(-kPi, kPi));
    const ActionVector j = ActionVector::polar(rng.uniform(0.1, 30), rng.uniform(-kPi, kPi));
    Mediator weighted(MediatorConfig{}, DriveConfig{}), autonomous(MediatorConfig{}, DriveConfig{}),
        teleop(MediatorConfig{}, DriveConfig{});
    const ActionVector w1 = weighted.step(inputs(Mode::kWeighted, a, j, 1.0), s.scene).blended;
    EXPECT_TRUE(same(w1, autonomous.step(inputs(Mode::kAutonomous, a, j), s.scene).blended)) << k;
    Mediator weighted0(MediatorConfig{}, DriveConfig{});
    const ActionVector w0 = weighted0.step(inputs(Mode::kWeighted, a, j, 0.0), s.scene).blended;
    EXPECT_TRUE(same(w0, teleop.step(inputs(Mode::kTeleoperated, a, j), s.scene).blended)) << k;
  }
}

TEST(Sweep, TheEvaluatorNeverIncreasesAMagnitudeNorZeroesOrTurnsOne) {
  const CommandEvaluator ev(EvaluatorConfig{}, DriveConfig{});
  Rng rng(17);
  int lowered = 0;
  std::vector<EvaluatorNote> notes;
  notes.reserve(8);
  for (int k = 0; k < 5000; ++k) {
    LaserScan sc = scan({});
    for (int b = 0; b < 361; b += 1 + static_cast<int>(rng.below(30)))
      sc.ranges[static_cast<std::size_t>(b)] = static_cast<float>(rng.uniform(0.15, 2.0));
    Scene s(sc, rng.uniform() < 0.5 ? std::optional<Vec2>(Vec2(rng.uniform(-4, 4), rng.uniform(-4, 4))) : std::nullopt);
    const ActionVector v = ActionVector::polar(rng.uniform(0.01, 200), rng.uniform(-kPi, kPi));
    notes.clear();
    const Evaluation e = ev.evaluate(v, rng.uniform() < 0.2, s.scene, false, CommandSource::kJoystick, notes);
    EXPECT_LE(e.vector.magnitude(), v.magnitude() + kEps);
    EXPECT_GT(e.vector.magnitude(), 0.0);
    EXPECT_NEAR(e.vector.orientation(), v.orientation(), 1e-9);
    EXPECT_EQ(notes.size(), static_cast<std::size_t>(e.too_close) + static_cast<std::size_t>(e.away));
    lowered += e.factor < 1.0;
  }
  EXPECT_GT(lowered, 500);  // the sweep did exercise the lowering
}

TEST(Sweep, OverrideBypassesTheEvaluatorButNotTheEmergencyStop) {
  Rng rng(23);
  MediatorConfig with_override;
  for (int k = 0; k < 1000; ++k) {
    Scene s(scan({{180, static_cast<float>(rng.uniform(0.3, 0.6))}}), Vec2(-3.0, 0.0));  // wall ahead, interest behind
    const Mode mode = rng.uniform() < 0.5 ? Mode::kTeleoperated : Mode::kWeighted;
    const ActionVector a = ActionVector::polar(rng.uniform(5, 60), rng.uniform(-0.5, 0.5));
    const ActionVector j = ActionVector::polar(rng.uniform(5, 30), rng.uniform(-0.3, 0.3));  // into the wall, away
    Mediator m(with_override, DriveConfig{});
    MediatorInputs in = inputs(mode, a, j, rng.uniform());
    in.override_on = true;
    const MediatorOutput& out = m.step(in, s.scene);
    EXPECT_TRUE(same(out.joystick, j)) << "override: the operator's vector is unquestioned";
    bool reported = false;
    for (const auto& n : out.notes)
      if (n.source == CommandSource::kJoystick) {
        reported = true;
        EXPECT_FALSE(n.applied);
        EXPECT_NE(std::string(n.message).find("override"), std::string::npos);
      }
    EXPECT_TRUE(reported) << "the evaluator still reports";
    in.emergency_stop = true;
    const MediatorOutput& stopped = m.step(in, s.scene);
    EXPECT_EQ(stopped.command.linear, 0.0);
    EXPECT_EQ(stopped.command.angular, 0.0);
    EXPECT_TRUE(stopped.blended.is_zero());
  }
}

TEST(Sweep, EmergencyStopIsZeroInEveryMode) {
  Scene s(scan({}));
  for (Mode mode : {Mode::kAutonomous, Mode::kTeleoperated, Mode::kWeighted, Mode::kBehaviourSwitching,
                    Mode::kBehaviourWeighting}) {
    Mediator m(MediatorConfig{}, DriveConfig{});
    MediatorInputs in = inputs(mode, ActionVector::polar(50, 0.1), ActionVector::polar(30, 0.0));
    in.emergency_stop = true;
    const auto& out = m.step(in, s.scene);
    EXPECT_EQ(out.command.linear, 0.0) << mode_name(mode);
    EXPECT_EQ(out.command.angular, 0.0) << mode_name(mode);
  }
}

TEST(Sweep, NonFiniteSourcesNeverReachTheActuators) {
  Scene s(scan({}));
  const double nan = std::nan(""), inf = std::numeric_limits<double>::infinity();
  for (Mode mode : {Mode::kAutonomous, Mode::kTeleoperated, Mode::kWeighted}) {
    Mediator m(MediatorConfig{}, DriveConfig{});
    MediatorInputs in = inputs(mode, ActionVector::components(nan, 1), ActionVector::components(inf, 0));
    in.waypoint = ActionVector::components(1, nan);
    in.waypoint_active = true;
    const auto& out = m.step(in, s.scene);
    EXPECT_TRUE(std::isfinite(out.command.linear) && std::isfinite(out.command.angular)) << mode_name(mode);
    EXPECT_EQ(out.command.linear, 0.0);
    EXPECT_EQ(out.command.angular, 0.0);
  }
}

// ---- the command evaluator ----

TEST(Evaluator, LowersACommandIntoAnObstacleAndSaysWhy) {
  const CommandEvaluator ev(EvaluatorConfig{}, DriveConfig{});  // 1 s horizon, clearance 0.35 m, factor 0.5
  Scene s(scan({{180, 0.6f}}));  // 0.6 m straight ahead
  std::vector<EvaluatorNote> notes;
  notes.reserve(8);
  const ActionVector v = ActionVector::polar(20.0, 0.0);  // 0.33 m/s: 0.33 m ahead after 1 s, 0.27 m from the return
  const Evaluation e = ev.evaluate(v, false, s.scene, false, CommandSource::kAutonomy, notes);
  EXPECT_TRUE(e.too_close);
  EXPECT_NEAR(e.clearance_now, 0.6, 1e-6);
  EXPECT_NEAR(e.clearance_predicted, 0.6 - 20.0 / 30.0 * 0.5, 1e-6);
  EXPECT_NEAR(e.vector.magnitude(), 10.0, 1e-9);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0].reason, EvaluatorReason::kTooCloseToObstacle);
  EXPECT_TRUE(notes[0].applied);
  EXPECT_NE(std::string(notes[0].message).find("autonomy: within 1.0 s it would pass 0.27 m from an obstacle"),
            std::string::npos)
      << notes[0].message;
  // A saturating magnitude is lowered below saturation, so the robot does slow down.
  notes.clear();
  const Evaluation big = ev.evaluate(ActionVector::polar(200.0, 0.0), false, s.scene, false, CommandSource::kAutonomy, notes);
  EXPECT_NEAR(big.vector.magnitude(), 15.0, 1e-9);
  EXPECT_LT(to_velocity(big.vector, DriveConfig{}).linear, to_velocity(ActionVector::polar(200.0, 0.0), DriveConfig{}).linear);
}

TEST(Evaluator, TurningInPlaceOrBackingOffIsNotFlagged) {
  const CommandEvaluator ev(EvaluatorConfig{}, DriveConfig{});
  Scene s(scan({{180, 0.3f}}));  // already too close
  std::vector<EvaluatorNote> notes;
  notes.reserve(8);
  EXPECT_FALSE(ev.evaluate(ActionVector::polar(30, kPi / 2), false, s.scene, false, CommandSource::kJoystick, notes).too_close);
  EXPECT_FALSE(ev.evaluate(ActionVector::polar(30, kPi), true, s.scene, false, CommandSource::kJoystick, notes).too_close);
  EXPECT_TRUE(notes.empty());
  EXPECT_TRUE(ev.evaluate(ActionVector::polar(30, 0.05), false, s.scene, false, CommandSource::kJoystick, notes).too_close);
}

TEST(Evaluator, ReversingIsCheckedAgainstTheMapBehind) {
  const CommandEvaluator ev(EvaluatorConfig{}, DriveConfig{});
  Scene s(scan({}));  // nothing in front
  OccupancyGrid map(GridGeometry::covering(-5, -5, 5, 5, 0.02), {});
  map.begin_cycle(1);
  for (double y = -1.0; y <= 1.0; y += 0.02) map.hit({-0.6, y});  // a wall 0.6 m behind the robot, seen earlier
  s.scene.map = &map;
  std::vector<EvaluatorNote> notes;
  notes.reserve(8);
  const Evaluation e = ev.evaluate(ActionVector::polar(30, kPi), true, s.scene, false, CommandSource::kJoystick, notes);
  EXPECT_TRUE(e.too_close);
  EXPECT_LT(e.clearance_predicted, 0.35);
  EXPECT_LT(e.vector.magnitude(), 30.0);
}

TEST(Evaluator, LowersACommandAwayFromAnUnidentifiedObjectOfInterest) {
  const CommandEvaluator ev(EvaluatorConfig{}, DriveConfig{});
  Scene s(scan({}), Vec2(3.0, 0.0));  // an object of interest 3 m ahead
  std::vector<EvaluatorNote> notes;
  notes.reserve(8);
  EXPECT_FALSE(ev.evaluate(ActionVector::polar(30, 0.0), false, s.scene, false, CommandSource::kWaypoints, notes).away);
  const Evaluation e = ev.evaluate(ActionVector::polar(30, kPi), true, s.scene, false, CommandSource::kWaypoints, notes);
  EXPECT_TRUE(e.away);
  EXPECT_NEAR(e.interest_now, 3.0, 1e-9);
  EXPECT_NEAR(e.interest_predicted, 3.5, 1e-6);
  EXPECT_NEAR(e.vector.magnitude(), 15.0, 1e-9);
  ASSERT_EQ(notes.size(), 1u);
  EXPECT_EQ(notes[0].reason, EvaluatorReason::kAwayFromObjectOfInterest);
  EXPECT_EQ(notes[0].source, CommandSource::kWaypoints);
  // Both at once multiply: forward-right into a return 0.5 m away at -30 deg, away from an object 3 m to the left.
  Scene both(scan({{120, 0.5f}}), Vec2(0.0, 3.0));
  notes.clear();
  const Evaluation e2 = ev.evaluate(ActionVector::polar(30, -kPi / 4), false, both.scene, false,
                                    CommandSource::kJoystick, notes);
  EXPECT_TRUE(e2.too_close);
  EXPECT_TRUE(e2.away);
  EXPECT_NEAR(e2.factor, 0.25, 1e-12);
  EXPECT_NEAR(e2.vector.magnitude(), 7.5, 1e-9);
  EXPECT_EQ(notes.size(), 2u);
}

TEST(Evaluator, TheAutonomyIsEvaluatedInEveryModeThatExecutesIt) {
  Scene s(scan({{180, 0.6f}}));
  for (Mode mode : {Mode::kAutonomous, Mode::kWeighted, Mode::kBehaviourSwitching, Mode::kBehaviourWeighting}) {
    Mediator m(MediatorConfig{}, DriveConfig{});
    MediatorInputs in = inputs(mode, ActionVector::polar(20, 0.0), {});
    in.override_on = true;  // override is for the operator's commands, not the robot's own
    const auto& out = m.step(in, s.scene);
    ASSERT_EQ(out.notes.size(), 1u) << mode_name(mode);
    EXPECT_EQ(out.notes[0].source, CommandSource::kAutonomy);
    EXPECT_TRUE(out.notes[0].applied);
    EXPECT_NEAR(out.autonomy.magnitude(), 10.0, 1e-9);
  }
}

TEST(Evaluator, DisabledChangesNothing) {
  EvaluatorConfig off;
  off.enabled = false;
  const CommandEvaluator ev(off, DriveConfig{});
  Scene s(scan({{180, 0.4f}}));
  std::vector<EvaluatorNote> notes;
  notes.reserve(8);
  const ActionVector v = ActionVector::polar(30, 0.0);
  EXPECT_TRUE(same(ev.evaluate(v, false, s.scene, false, CommandSource::kAutonomy, notes).vector, v));
  EXPECT_TRUE(notes.empty());
}

}  // namespace
}  // namespace usar::controller
