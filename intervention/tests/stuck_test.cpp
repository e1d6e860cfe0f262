// stuck recogniser: recorded runs of the real simulation and hand-made near misses.
#include <gtest/gtest.h>

#include "intervention/core/recognisers/stuck.h"
#include "intervention/tests/recording.h"

namespace usar::intervention {
namespace {

using test::config_of;
using test::load_cycles;
using test::replay;
using test::Sequence;

const std::string kCorner = test::data_file("corner_run.csv");

TEST(Stuck, RecordedRobotDrivenIntoACornerRaisesOnceWithin2sAndClearsWhenItBacksOut) {
  const auto cycles = load_cycles(kCorner, "robot_1");
  ASSERT_GT(cycles.size(), 300u);
  // When it stopped: the first commanded cycle whose odometry speed is ~0 (from perception, not truth).
  Tick stopped = 0;
  for (const auto& c : cycles)
    if (c.has_command && c.commanded.linear > 0.1 && std::abs(c.measured_linear) < 0.01 && c.tick > 10) {
      stopped = c.tick;
      break;
    }
  ASSERT_GT(stopped, 0u);
  const auto r = replay(config_of("stuck"), cycles);
  const auto raised = r.of(AlertEventKind::kRaised);
  ASSERT_EQ(raised.size(), 1u) << "one alert for one wedge, no duplicates";
  EXPECT_LE(raised[0]->alert.raised_tick, stopped + 20) << "within 2 s of sim time";
  EXPECT_GE(raised[0]->alert.raised_tick, stopped) << "not before it stopped";
  EXPECT_NE(raised[0]->alert.message.find("robot_1 is stuck"), std::string::npos) << raised[0]->alert.message;
  // It reverses from tick 90 (9 s): the alert resolves itself, after the hysteresis, soon after.
  const auto resolved = r.of(AlertEventKind::kResolved);
  ASSERT_EQ(resolved.size(), 1u);
  EXPECT_EQ(resolved[0]->alert.resolved_by, "auto");
  const Tick resolved_tick = static_cast<Tick>(resolved[0]->at.seconds() * 10 + 0.5);
  EXPECT_GT(resolved_tick, 90u);
  EXPECT_LE(resolved_tick, 90u + 12u);
}

TEST(Stuck, RecordedRobotTurningInPlaceIsNeverStuck) {
  const auto cycles = load_cycles(kCorner, "robot_2");
  ASSERT_GT(cycles.size(), 300u);
  const auto r = replay(config_of("stuck"), cycles);
  EXPECT_EQ(r.active_count(), 0);
  EXPECT_TRUE(r.events.empty());
}

TEST(Stuck, RecordedRobotCruisingTurningAndStoppingIsNeverStuck) {
  const auto r = replay(config_of("stuck"), load_cycles(kCorner, "robot_3"));
  EXPECT_EQ(r.active_count(), 0);
}

TEST(Stuck, CommandedButNotMovingIsStuckAfterTheLookback) {
  Sequence s;
  s.repeat(10, {0.3, 0.0}, {0.0, 0.0});
  const auto r = replay(config_of("stuck"), s.cycles());
  EXPECT_EQ(r.first_active(), 4) << "the thesis rule: same position as 4 cycles ago";
  EXPECT_EQ(r.of(AlertEventKind::kRaised).size(), 1u);
  EXPECT_EQ(r.of(AlertEventKind::kRaised)[0]->alert.raised_tick, 6u) << "raise_after_cycles = 3";
}

TEST(Stuck, NearMissesAreQuiet) {
  const auto cfg = config_of("stuck");
  {  // moving normally
    Sequence s;
    s.repeat(30, {0.3, 0.0}, {0.3, 0.0});
    EXPECT_EQ(replay(cfg, s.cycles()).active_count(), 0) << "moving";
  }
  {  // creeping slowly but steadily: judged over a longer window, still moving
    Sequence s;
    s.repeat(40, {0.03, 0.0}, {0.03, 0.0});
    EXPECT_EQ(replay(cfg, s.cycles()).active_count(), 0) << "creeping at 3 cm/s";
  }
  {  // a tight arc: the centre moves little but as much as the commands ask
    Sequence s;
    s.repeat(40, {0.05, 1.5}, {0.05, 1.5});
    EXPECT_EQ(replay(cfg, s.cycles()).active_count(), 0) << "tight arc";
  }
  {  // commanded to stand still, standing still
    Sequence s;
    s.repeat(20, {0.0, 0.0}, {0.0, 0.0});
    EXPECT_EQ(replay(cfg, s.cycles()).active_count(), 0) << "standing still as told";
  }
  {  // below min_speed
    Sequence s;
    s.repeat(40, {0.015, 0.0}, {0.0, 0.0});
    EXPECT_EQ(replay(cfg, s.cycles()).active_count(), 0) << "below min_speed";
  }
  {  // reversing, then told to go forward: still slowing down, odometry shows motion
    Sequence s;
    s.repeat(10, {-0.25, 0.0}, {-0.25, 0.0});
    s.cycle({0.45, 0.0}, {-0.15, 0.0}).cycle({0.45, 0.0}, {-0.05, 0.0}).cycle({0.45, 0.0}, {0.05, 0.0});
    s.cycle({0.45, 0.0}, {0.15, 0.0}).cycle({0.45, 0.0}, {0.25, 0.0}).repeat(10, {0.45, 0.0}, {0.45, 0.0});
    EXPECT_EQ(replay(cfg, s.cycles()).active_count(), 0) << "decelerating from reverse";
  }
}

TEST(Stuck, PivotingOrSlidingSidewaysAgainstAnObstacleIsStuck) {
  // Pushing forward (heading +y) against an edge: the centre slides 2.7 cm/s sideways, no forward progress.
  Sequence s(Pose2D{0.0, 0.0, kPi / 2});
  for (int i = 0; i < 20; ++i) {
    s.cycle({0.37, -0.38}, {0.0, 0.0}, 0.007, {}, 0.0027 * i);
  }
  const auto r = replay(config_of("stuck"), s.cycles());
  EXPECT_EQ(r.first_active(), 4);
  ASSERT_EQ(r.of(AlertEventKind::kRaised).size(), 1u);
  const auto& ev = r.of(AlertEventKind::kRaised)[0]->alert.evidence;
  auto value = [&](const std::string& n) -> double {
    for (const auto& e : ev)
      if (e.name == n) return e.value;
    return NAN;
  };
  EXPECT_NEAR(value("moved_m"), 4 * 0.0027, 1e-6) << "its centre moved";
  EXPECT_LT(std::abs(value("progress_m")), 0.002) << "but not the way it was told to go";
}

TEST(Stuck, SlowCommandsIntoAWallAreJudgedOverALongerWindow) {
  Sequence s;
  s.repeat(30, {0.045, 0.0}, {0.0, 0.0});
  const auto r = replay(config_of("stuck"), s.cycles());
  // 4 cm at 4.5 cm/s takes 9 cycles.
  EXPECT_EQ(r.first_active(), 9);
  EXPECT_EQ(r.of(AlertEventKind::kRaised).size(), 1u);
}

TEST(Stuck, ContactJitterDoesNotClearItAndFlappingDoesNotRaiseIt) {
  {
    Sequence s;
    for (int i = 0; i < 40; ++i) s.cycle({0.3, 0.0}, {0.0, 0.0}, 0.004, {}, (i % 2 == 0 ? 1 : -1) * 0.003);
    const auto r = replay(config_of("stuck"), s.cycles());
    EXPECT_EQ(r.of(AlertEventKind::kRaised).size(), 1u) << "3 mm of jitter is no progress";
    EXPECT_TRUE(r.of(AlertEventKind::kResolved).empty());
  }
  {
    // Stuck for 2 cycles, free for 2 (a robot bumping along): never 3 consecutive cycles.
    Sequence s;
    s.repeat(4, {0.3, 0.0}, {0.0, 0.0});
    for (int k = 0; k < 10; ++k) s.repeat(1, {0.3, 0.0}, {0.0, 0.0}).repeat(2, {0.3, 0.0}, {0.6, 0.0});
    const auto r = replay(config_of("stuck"), s.cycles());
    EXPECT_GT(r.active_count(), 0);
    EXPECT_TRUE(r.of(AlertEventKind::kRaised).empty()) << "hysteresis: raise_after_cycles consecutive cycles";
  }
}

TEST(Stuck, ClearsOnlyAfterClearAfterCyclesOfMovement) {
  Sequence s;
  s.repeat(12, {0.3, 0.0}, {0.0, 0.0});  // stuck: raised at tick 6
  s.repeat(20, {0.3, 0.0}, {0.3, 0.0});  // free
  const auto r = replay(config_of("stuck"), s.cycles());
  ASSERT_EQ(r.of(AlertEventKind::kResolved).size(), 1u);
  // The first cycle with progress >= 1 cm over the window is tick 13 (one tick of 3 cm); 5 absent cycles: 17.
  EXPECT_NEAR(r.of(AlertEventKind::kResolved)[0]->at.seconds(), 1.7, 1e-9);
}

TEST(Stuck, InvalidInputGivesNoVerdict) {
  const auto cfg = config_of("stuck");
  {
    Sequence s;
    s.repeat(10, {NAN, 0.0}, {0.0, 0.0});
    EXPECT_EQ(replay(cfg, s.cycles()).active_count(), 0) << "NaN command";
  }
  {
    Sequence s(Pose2D{NAN, 0.0, 0.0});
    s.repeat(10, {0.3, 0.0}, {0.0, 0.0});
    EXPECT_EQ(replay(cfg, s.cycles()).active_count(), 0) << "NaN pose";
  }
  {
    // Commands missing (lost): no judgement over a window with a hole in it.
    Sequence s;
    s.repeat(10, {0.3, 0.0}, {0.0, 0.0});
    auto cycles = s.cycles();
    for (std::size_t i = 0; i < cycles.size(); i += 2) cycles[i].has_command = false;
    EXPECT_EQ(replay(cfg, cycles).active_count(), 0) << "commands missing";
  }
}

TEST(Stuck, ParametersComeFromTheConfiguration) {
  Sequence s;
  s.repeat(10, {0.3, 0.0}, {0.0, 0.0});
  const auto r = replay(config_of("stuck", {{"lookback_cycles", 8}}), s.cycles());
  EXPECT_EQ(r.first_active(), 8);
  Sequence slow;
  slow.repeat(20, {0.3, 0.0}, {0.015, 0.0});  // 6 mm in 4 cycles
  EXPECT_GT(replay(config_of("stuck"), slow.cycles()).active_count(), 0);
  EXPECT_EQ(replay(config_of("stuck", {{"tolerance_m", 0.005}}), slow.cycles()).active_count(), 0);
}

TEST(Stuck, UnicycleDisplacementIsExactForArcs) {
  // A quarter circle of radius 1: displacement sqrt(2).
  const Vec2 d = unicycle_displacement(Pose2D{0, 0, 0}, {{Velocity{1.0, 1.0}, kPi / 2}});
  EXPECT_NEAR(d.x(), 1.0, 1e-12);
  EXPECT_NEAR(d.y(), 1.0, 1e-12);
  const Vec2 straight = unicycle_displacement(Pose2D{0, 0, kPi / 2}, {{Velocity{0.5, 0.0}, 2.0}});
  EXPECT_NEAR(straight.x(), 0.0, 1e-12);
  EXPECT_NEAR(straight.y(), 1.0, 1e-12);
}

}  // namespace
}  // namespace usar::intervention
