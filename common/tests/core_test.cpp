#include <gtest/gtest.h>

#include <cmath>

#include "common/core/geometry.h"
#include "common/core/log.h"
#include "common/core/params.h"
#include "common/core/rng.h"
#include "common/core/sim_time.h"

namespace usar {
namespace {

TEST(Geometry, WrapAngleStaysInHalfOpenInterval) {
  for (double a = -20.0; a <= 20.0; a += 0.037) {
    const double w = wrap_angle(a);
    EXPECT_GT(w, -kPi);
    EXPECT_LE(w, kPi);
    EXPECT_NEAR(std::cos(w), std::cos(a), 1e-12);
    EXPECT_NEAR(std::sin(w), std::sin(a), 1e-12);
  }
  EXPECT_DOUBLE_EQ(wrap_angle(kPi), kPi);
  EXPECT_DOUBLE_EQ(wrap_angle(-kPi), kPi);
}

TEST(Geometry, LocalAndWorldFramesAreInverse) {
  const Pose2D p{2.0, -1.0, 0.7};
  for (const Vec2& v : {Vec2(1, 0), Vec2(0, 1), Vec2(-3, 2.5)}) {
    const Vec2 back = p.to_local(p.to_world(v));
    EXPECT_NEAR(back.x(), v.x(), 1e-12);
    EXPECT_NEAR(back.y(), v.y(), 1e-12);
  }
  // A point one metre ahead of a robot facing +y is at bearing 0.
  const Pose2D north{0, 0, kPi / 2};
  EXPECT_NEAR(north.bearing_to({0, 1}), 0.0, 1e-12);
  EXPECT_NEAR(north.bearing_to({-1, 0}), kPi / 2, 1e-12);  // to the robot's left
}

TEST(SimTime, RoundsSecondsToNanoseconds) {
  EXPECT_EQ(SimTime::from_seconds(0.1).ns, 100000000);
  EXPECT_EQ(SimTime::from_seconds(12.3456789).ns, 12345678900);
  EXPECT_DOUBLE_EQ(SimTime::from_ms(250).seconds(), 0.25);
}

TEST(Rng, IsDeterministicPerSeedAndUniformInRange) {
  Rng a(7), b(7), c(8);
  bool differs = false;
  for (int i = 0; i < 1000; ++i) {
    const double x = a.uniform();
    EXPECT_EQ(x, b.uniform());
    if (x != c.uniform()) differs = true;
    EXPECT_GE(x, 0.0);
    EXPECT_LT(x, 1.0);
  }
  EXPECT_TRUE(differs);
  double sum = 0, sq = 0;
  Rng n(3);
  for (int i = 0; i < 20000; ++i) {
    const double z = n.normal();
    sum += z;
    sq += z * z;
  }
  EXPECT_NEAR(sum / 20000, 0.0, 0.05);
  EXPECT_NEAR(sq / 20000, 1.0, 0.05);
  EXPECT_NE(derive_seed(1, "robot_1"), derive_seed(1, "robot_2"));
}

TEST(Params, CheckNamesValueAndRange) {
  const ParamSpec gain{"gain", 1, 0, 1000, "", "", false};
  EXPECT_EQ(check_param(gain, 5), "");
  EXPECT_EQ(check_param(gain, -5), "gain = -5 is out of range (allowed: 0 .. 1000)");
  EXPECT_EQ(check_param(gain, std::nan("")), "gain = nan is not a finite number");
  const ParamSpec cycles{"persistence", 100, 1, 1e5, "cycles", "", true};
  EXPECT_EQ(check_param(cycles, 2.5), "persistence = 2.5 must be a whole number");
  ParamSet s;
  s.set("gain", 2);
  s.set("bogus", 1);
  const auto errors = check_params({gain}, s);
  ASSERT_EQ(errors.size(), 1u);
  EXPECT_EQ(errors[0], "unknown parameter 'bogus' (allowed: gain)");
}

}  // namespace
}  // namespace usar

TEST(LogThrottle, OneMessagePerPeriodPerKeyWithTheCountHeldBack) {
  using namespace std::chrono_literals;
  usar::log::Throttle t(10s, 2);
  const auto t0 = usar::log::Throttle::Clock::time_point{} + 100s;
  std::uint64_t held = 99;
  EXPECT_TRUE(t.allow("robot_1", t0, &held));
  EXPECT_EQ(held, 0u);
  EXPECT_FALSE(t.allow("robot_1", t0 + 1s, &held));
  EXPECT_FALSE(t.allow("robot_1", t0 + 9s, &held));
  EXPECT_TRUE(t.allow("robot_2", t0 + 1s, &held));  // another key is not held back
  EXPECT_TRUE(t.allow("robot_1", t0 + 10s, &held));
  EXPECT_EQ(held, 2u);
  // Beyond max_keys, new keys share one entry (a flood of invented names cannot grow it).
  EXPECT_TRUE(t.allow("x1", t0 + 11s));
  EXPECT_FALSE(t.allow("x2", t0 + 12s));
  EXPECT_FALSE(t.allow("x3", t0 + 13s));
}
