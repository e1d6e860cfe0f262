// Formula tests: action vectors (thesis eq. 3.1-3.5), each motor schema
// (eq. 4.1-4.7), behaviours (eq. 3.4) and the drive mapping.
#include <gtest/gtest.h>

#include <cmath>

#include "robot_controller/core/action_vector.h"
#include "robot_controller/core/behaviour.h"
#include "robot_controller/core/drive.h"
#include "robot_controller/core/schema_types.h"
#include "robot_controller/core/schemas/avoid_static_obstacles.h"
#include "robot_controller/core/schemas/move_ahead.h"
#include "robot_controller/core/schemas/move_to_goal.h"
#include "robot_controller/core/schemas/noise.h"

namespace usar::controller {
namespace {

constexpr double kEps = 1e-9;

LaserScan scan_with(int beams, double fov, std::initializer_list<std::pair<int, float>> returns) {
  LaserScan s;
  s.angle_min = -fov / 2;
  s.angle_increment = fov / (beams - 1);
  s.range_max = 8.0;
  s.ranges.assign(static_cast<std::size_t>(beams), std::numeric_limits<float>::infinity());
  for (const auto& [i, r] : returns) s.ranges[static_cast<std::size_t>(i)] = r;
  return s;
}

struct Fixture {
  Perception perception;
  ObstaclesSchema obstacles;
  SchemaContext ctx(std::optional<Vec2> goal = std::nullopt) {
    obstacles.update(perception.laser);
    return SchemaContext{perception, obstacles, goal};
  }
};

TEST(ActionVector, ComponentFormAndOrientationFollowEq33And35WithAtan2) {
  // eq. 3.3: x = M cos(theta), y = M sin(theta); eq. 3.5 resolved as atan2(y, x).
  for (double m : {0.5, 1.0, 30.0})
    for (double th = -3.1; th <= 3.1; th += 0.37) {
      const ActionVector v = ActionVector::polar(m, th);
      EXPECT_NEAR(v.x(), m * std::cos(th), kEps);
      EXPECT_NEAR(v.y(), m * std::sin(th), kEps);
      EXPECT_NEAR(v.magnitude(), m, kEps);
      EXPECT_NEAR(v.orientation(), th, kEps);
    }
  // Straight ahead is 0, left +pi/2, right -pi/2, behind pi: the thesis's arctan(x/y) would give pi/2 for ahead.
  EXPECT_NEAR(ActionVector::components(1, 0).orientation(), 0.0, kEps);
  EXPECT_NEAR(ActionVector::components(0, 1).orientation(), kPi / 2, kEps);
  EXPECT_NEAR(ActionVector::components(0, -1).orientation(), -kPi / 2, kEps);
  EXPECT_NEAR(ActionVector::components(-1, 0).orientation(), kPi, kEps);
  EXPECT_EQ(ActionVector{}.orientation(), 0.0);
}

TEST(ActionVector, GainMultipliesTheMagnitudeOnlyEq32) {
  const ActionVector v = ActionVector::polar(2.0, 0.8).scaled(30.0);
  EXPECT_NEAR(v.magnitude(), 60.0, kEps);
  EXPECT_NEAR(v.orientation(), 0.8, kEps);
}

TEST(MoveAhead, IsGainTimesOneStraightAheadEq41) {
  Fixture f;
  MoveAhead s;
  const ActionVector v = s.update(f.ctx());
  EXPECT_NEAR(v.magnitude(), 1.0, kEps);
  EXPECT_NEAR(v.orientation(), 0.0, kEps);
}

TEST(Noise, UnitVectorHeldForPersistenceCyclesInTheWorldFrameEq42) {
  Fixture f;
  Noise s(5, 42);
  std::vector<double> headings;
  for (int k = 0; k < 20; ++k) {
    f.perception.pose.theta = 0.1 * k;  // the robot turns; a world-frame heading stays put
    const ActionVector v = s.update(f.ctx());
    EXPECT_NEAR(v.magnitude(), 1.0, kEps);
    EXPECT_NEAR(wrap_angle(v.orientation() + f.perception.pose.theta), wrap_angle(s.heading()), 1e-9);
    headings.push_back(s.heading());
  }
  for (int k = 0; k < 20; ++k) EXPECT_EQ(headings[static_cast<std::size_t>(k)], headings[static_cast<std::size_t>(k / 5 * 5)]) << k;
  EXPECT_NE(headings[0], headings[5]);
}

TEST(Noise, HeadingsCoverTheWholeCircleAndAreDeterministic) {
  Fixture f;
  Noise a(1, 9), b(1, 9);
  int left = 0, right = 0, behind = 0;
  for (int k = 0; k < 4000; ++k) {
    const double o = a.update(f.ctx()).orientation();
    EXPECT_EQ(o, b.update(f.ctx()).orientation());
    left += o > 0.3;
    right += o < -0.3;
    behind += std::abs(o) > kPi / 2;
  }
  // The thesis's 0..pi/2 would only ever pull left; the full circle pulls every way, about evenly.
  EXPECT_NEAR(left / 4000.0, 0.5 - 0.3 / (2 * kPi), 0.03);
  EXPECT_NEAR(right / 4000.0, 0.5 - 0.3 / (2 * kPi), 0.03);
  EXPECT_NEAR(behind / 4000.0, 0.5, 0.03);
}

TEST(MoveToGoal, OneOverDistanceTowardsThePointEq43) {
  Fixture f;
  f.perception.pose = {1.0, 2.0, kPi / 2};  // facing +y
  MoveToGoal s(0.25);
  for (const Vec2& g : {Vec2(1.0, 6.0), Vec2(-1.0, 2.0), Vec2(4.0, -2.0)}) {
    const ActionVector v = s.update(f.ctx(g));
    const double d = (g - Vec2(1.0, 2.0)).norm();
    EXPECT_NEAR(v.magnitude(), 1.0 / d, kEps);
    // orientation = direction of the point - the robot's heading
    EXPECT_NEAR(v.orientation(), wrap_angle(std::atan2(g.y() - 2.0, g.x() - 1.0) - kPi / 2), kEps);
  }
  EXPECT_NEAR(s.update(f.ctx(Vec2(1.0, 2.1))).magnitude(), 4.0, kEps);  // bounded by min_distance
  EXPECT_TRUE(s.update(f.ctx()).is_zero());                              // no goal, no urge
}

TEST(AvoidStaticObstacles, FallOffIsOneInsideTheMarginAndZeroAtTheInfluence) {
  const double infl = 1.28, margin = 0.3;
  EXPECT_DOUBLE_EQ(AvoidStaticObstacles::falloff(0.1, infl, margin, 2), 1.0);
  EXPECT_DOUBLE_EQ(AvoidStaticObstacles::falloff(0.3, infl, margin, 2), 1.0);
  EXPECT_NEAR(AvoidStaticObstacles::falloff(0.79, infl, margin, 1), 0.5, kEps);
  EXPECT_NEAR(AvoidStaticObstacles::falloff(0.79, infl, margin, 2), 0.25, kEps);
  EXPECT_DOUBLE_EQ(AvoidStaticObstacles::falloff(1.28, infl, margin, 2), 0.0);
  EXPECT_DOUBLE_EQ(AvoidStaticObstacles::falloff(5.0, infl, margin, 2), 0.0);
  // Monotone: nearer is never weaker (the thesis's 1 - 1/d^2 grows with d).
  double last = 2.0;
  for (double d = 0.0; d < 2.0; d += 0.01) {
    const double m = AvoidStaticObstacles::falloff(d, infl, margin, 2);
    EXPECT_LE(m, last);
    last = m;
  }
}

TEST(AvoidStaticObstacles, EachReturnPushesFromItTowardsTheRobotEq44To47) {
  Fixture f;
  // 361 beams over 180 deg: 0.5 deg apart, the thesis's SICK, so each return weighs 1.
  f.perception.laser = scan_with(361, kPi, {{180, 0.79f}});  // one return straight ahead at 0.79 m
  AvoidStaticObstacles s(1.28, 0.3, 2.0);
  ActionVector v = s.update(f.ctx());
  EXPECT_NEAR(v.magnitude(), 0.25, 1e-6);
  EXPECT_NEAR(std::abs(v.orientation()), kPi, 1e-6);  // pi + bearing 0: straight back
  // One on the left at 0.3 m pushes right with full strength.
  f.perception.laser = scan_with(361, kPi, {{360, 0.3f}});
  v = s.update(f.ctx());
  EXPECT_NEAR(v.magnitude(), 1.0, 1e-6);
  EXPECT_NEAR(v.orientation(), -kPi / 2, 1e-6);
  // Two returns sum in component form (eq. 4.6): ahead 0.3 and left 0.3 give (-1, -1).
  f.perception.laser = scan_with(361, kPi, {{180, 0.3f}, {360, 0.3f}});
  v = s.update(f.ctx());
  EXPECT_NEAR(v.x(), -1.0, 1e-6);
  EXPECT_NEAR(v.y(), -1.0, 1e-6);
  // Returns at or beyond the influence, +inf (no return) and NaN add nothing.
  f.perception.laser = scan_with(361, kPi, {{10, 1.29f}, {20, 3.0f}, {30, std::nanf("")}});
  EXPECT_TRUE(s.update(f.ctx()).is_zero());
}

TEST(AvoidStaticObstacles, StrengthDoesNotDependOnTheBeamCount) {
  // A wall 0.6 m ahead seen with 361 and with 91 beams repels about equally.
  auto wall = [](int beams) {
    LaserScan s = scan_with(beams, kPi, {});
    for (std::size_t i = 0; i < s.ranges.size(); ++i) {
      const double b = s.bearing(i);
      if (std::cos(b) > 0.2) s.ranges[i] = static_cast<float>(0.6 / std::cos(b));
    }
    return s;
  };
  Fixture f;
  AvoidStaticObstacles s(1.28, 0.3, 2.0);
  f.perception.laser = wall(361);
  const double m361 = s.update(f.ctx()).magnitude();
  f.perception.laser = wall(91);
  const double m91 = s.update(f.ctx()).magnitude();
  EXPECT_GT(m361, 10.0);
  EXPECT_NEAR(m91 / m361, 1.0, 0.05);
}

TEST(Behaviour, IsTheSumOfTheGainedSchemaVectorsEq34) {
  Fixture f;
  f.perception.pose = {0, 0, 0};
  f.perception.laser = scan_with(361, kPi, {{180, 0.79f}});
  Behaviour b(thesis_explore_behaviour(), 5);
  std::vector<SchemaOutput> out(kMaxSchemasPerBehaviour);
  const Vec2 goal(0.0, 2.0);
  const ActionVector sum = b.evaluate(f.ctx(goal), out);
  ASSERT_EQ(b.size(), 4);
  ActionVector expected;
  for (int i = 0; i < b.size(); ++i) expected += out[static_cast<std::size_t>(i)].vector;
  EXPECT_NEAR(sum.x(), expected.x(), kEps);
  EXPECT_NEAR(sum.y(), expected.y(), kEps);
  // Each output is its schema's formula times its gain (the thesis's defaults).
  EXPECT_EQ(out[0].type, "noise");
  EXPECT_NEAR(out[0].vector.magnitude(), 10.0, kEps);
  EXPECT_EQ(out[1].type, "move_ahead");
  EXPECT_NEAR(out[1].vector.magnitude(), 30.0, kEps);
  EXPECT_NEAR(out[1].vector.orientation(), 0.0, kEps);
  EXPECT_EQ(out[2].type, "avoid_static_obstacles");
  EXPECT_NEAR(out[2].vector.magnitude(), 2.0 * 0.25, 1e-6);
  EXPECT_EQ(out[3].type, "move_to_goal");
  EXPECT_NEAR(out[3].vector.magnitude(), 80.0 / 2.0, kEps);
  EXPECT_NEAR(out[3].vector.orientation(), kPi / 2, kEps);
}

TEST(ThesisExplore, ShipsTheThesisDefaults) {
  const BehaviourConfig b = thesis_explore_behaviour();
  ASSERT_EQ(b.schemas.size(), 4u);
  auto find = [&](const char* type) {
    for (const auto& s : b.schemas)
      if (s.type == type) return s;
    ADD_FAILURE() << type;
    return SchemaConfig{};
  };
  EXPECT_EQ(find("noise").gain, 10.0);
  EXPECT_EQ(find("noise").params.get_or("persistence", 0), 100.0);
  EXPECT_EQ(find("move_ahead").gain, 30.0);
  EXPECT_EQ(find("avoid_static_obstacles").gain, 2.0);
  EXPECT_EQ(find("avoid_static_obstacles").params.get_or("influence", 0), 1.28);
  EXPECT_EQ(find("move_to_goal").gain, 80.0);
}

TEST(Drive, AheadScalesSpeedByMagnitudeAndTurnsByOrientation) {
  const DriveConfig d;  // 0.5 m/s, 1.75 rad/s, full speed at 30
  Velocity v = to_velocity(ActionVector::polar(30.0, 0.0), d);
  EXPECT_NEAR(v.linear, 0.5, kEps);
  EXPECT_NEAR(v.angular, 0.0, kEps);
  v = to_velocity(ActionVector::polar(300.0, 0.0), d);  // saturates
  EXPECT_NEAR(v.linear, 0.5, kEps);
  v = to_velocity(ActionVector::polar(15.0, 0.0), d);
  EXPECT_NEAR(v.linear, 0.25, kEps);
  v = to_velocity(ActionVector::polar(30.0, kPi / 4), d);
  EXPECT_NEAR(v.linear, 0.5 * std::cos(kPi / 4), kEps);
  EXPECT_NEAR(v.angular, 1.75 * 0.5, kEps);
  v = to_velocity(ActionVector::polar(30.0, -kPi / 2), d);
  EXPECT_NEAR(v.linear, 0.0, kEps);
  EXPECT_NEAR(v.angular, -1.75, kEps);
}

TEST(Drive, BehindTurnsInPlaceOrReversesWhenAsked) {
  const DriveConfig d;
  Velocity v = to_velocity(ActionVector::polar(30.0, 2.5), d);
  EXPECT_EQ(v.linear, 0.0);
  EXPECT_NEAR(v.angular, 1.75, kEps);  // towards it, left
  v = to_velocity(ActionVector::polar(30.0, -2.5), d);
  EXPECT_NEAR(v.angular, -1.75, kEps);
  // Reverse (joystick pulled back and to the left): backwards, rear swinging left (clockwise).
  v = to_velocity(ActionVector::polar(30.0, kPi - 0.5), d, true);
  EXPECT_NEAR(v.linear, 0.5 * std::cos(kPi - 0.5), kEps);
  EXPECT_LT(v.linear, 0.0);
  EXPECT_NEAR(v.angular, 1.75 * 2.0 * (-0.5) / kPi, kEps);
  v = to_velocity(ActionVector::polar(30.0, kPi), d, true);  // straight back
  EXPECT_NEAR(v.linear, -0.5, kEps);
  EXPECT_NEAR(v.angular, 0.0, kEps);
}

// The thesis profile's drive (4.6: the vector gives "the direction and speed"):
// speed from the magnitude alone, so a vector pointing back at a wall keeps
// the robot driving forward while it turns.
TEST(Drive, MagnitudeSpeedDrivesOnWhileItTurns) {
  DriveConfig d;
  d.speed = DriveSpeed::kMagnitude;
  Velocity v = to_velocity(ActionVector::polar(30.0, 0.0), d);
  EXPECT_NEAR(v.linear, 0.5, kEps);
  EXPECT_NEAR(v.angular, 0.0, kEps);
  v = to_velocity(ActionVector::polar(30.0, kPi / 4), d);
  EXPECT_NEAR(v.linear, 0.5, kEps) << "no slowing for the turn";
  EXPECT_NEAR(v.angular, 1.75 * 0.5, kEps);
  v = to_velocity(ActionVector::polar(300.0, 2.5), d);  // behind, e.g. avoidance of a wall ahead
  EXPECT_NEAR(v.linear, 0.5, kEps) << "drives on";
  EXPECT_NEAR(v.angular, 1.75, kEps);
  v = to_velocity(ActionVector::polar(15.0, -kPi), d);
  EXPECT_NEAR(v.linear, 0.25, kEps);
  EXPECT_NEAR(v.angular, -1.75, kEps) << "the turn comes from the orientation alone (3.2)";
  v = to_velocity(ActionVector::polar(3.0, kPi / 4), d);
  EXPECT_NEAR(v.linear, 0.05, kEps);
  EXPECT_NEAR(v.angular, 1.75 * 0.5, kEps);
  // Reverse (the operator's joystick) is the same as in cosine mode.
  DriveConfig c;
  for (double th : {kPi - 0.5, kPi, -2.0}) {
    const Velocity a = to_velocity(ActionVector::polar(30.0, th), d, true);
    const Velocity b = to_velocity(ActionVector::polar(30.0, th), c, true);
    EXPECT_DOUBLE_EQ(a.linear, b.linear);
    EXPECT_DOUBLE_EQ(a.angular, b.angular);
  }
  // No turn-in-place memory in this mode: the mapper gives to_velocity()'s answer.
  DriveMapper m(d);
  for (double th : {3.0, -3.0, 3.0}) {
    const Velocity x = m.map(ActionVector::polar(30.0, th), false);
    EXPECT_NEAR(x.angular, 1.75 * std::clamp(2.0 * th / kPi, -1.0, 1.0), kEps);
  }
}

TEST(Drive, ZeroAndNonFiniteGiveExactlyZero) {
  const DriveConfig d;
  for (const ActionVector& a : {ActionVector{}, ActionVector::components(std::nan(""), 1.0),
                                ActionVector::components(1.0, std::numeric_limits<double>::infinity())}) {
    const Velocity v = to_velocity(a, d);
    EXPECT_EQ(v.linear, 0.0);
    EXPECT_EQ(v.angular, 0.0);
  }
}

TEST(Drive, NeverExceedsTheLimitsAnywhere) {
  const DriveConfig d;
  for (double m = 0.0; m < 200.0; m += 7.3)
    for (double th = -kPi; th <= kPi; th += 0.05)
      for (bool rev : {false, true}) {
        const Velocity v = to_velocity(ActionVector::polar(m, th), d, rev);
        EXPECT_LE(std::abs(v.linear), 0.5 + kEps);
        EXPECT_LE(std::abs(v.angular), 1.75 + kEps);
        if (!rev) {
          EXPECT_GE(v.linear, 0.0);  // forward mode never drives backwards
        }
      }
}

TEST(DriveMapper, KeepsTurningOneWayWhileTheVectorWobblesAcrossStraightBehind) {
  DriveMapper m(DriveConfig{});
  EXPECT_GT(m.map(ActionVector::polar(30.0, 2.9), false).angular, 0.0);
  // The vector crosses to -170 deg: within the hysteresis band, keep turning left.
  EXPECT_GT(m.map(ActionVector::polar(30.0, -2.97), false).angular, 0.0);
  EXPECT_GT(m.map(ActionVector::polar(30.0, 3.0), false).angular, 0.0);
  // Clearly to the right (-100 deg): turn right.
  EXPECT_LT(m.map(ActionVector::polar(30.0, -1.75), false).angular, 0.0);
  // Ahead: no memory left.
  EXPECT_GT(m.map(ActionVector::polar(30.0, 0.1), false).linear, 0.0);
  EXPECT_LT(m.map(ActionVector::polar(30.0, -3.0), false).angular, 0.0);
}

}  // namespace
}  // namespace usar::controller
