// Alert churn: the hold-off after an alert resolved itself (issue 21, item 4). A
// world with a victim behind a narrow gap, built here: a wall along x = 4 m with
// a 0.6 m gap at y = 0, a victim at (5, 0) behind it, and a robot patrolling
// along x = 1 m between y = -5 and y = 5 at 0.3 m/s. Its camera sees the victim
// only while the line of sight passes through the gap (about 8 s of every
// 33 s pass), always farther than 3 m: nothing about it changes, so one alert
// in 5 minutes is right; without the hold-off it is raised at every pass.
#include <gtest/gtest.h>

#include <cmath>
#include <iostream>
#include <vector>

#include "intervention/core/intervention_service.h"
#include "intervention/core/recogniser_types.h"
#include "intervention/core/recognisers/victim_spotted.h"
#include "intervention/tests/recording.h"

namespace usar::intervention {
namespace {

constexpr double kWallX = 4.0, kGapHalf = 0.3;
const Vec2 kVictim(5.0, 0.0);

// Whether the robot at `p` sees the victim: the line of sight crosses the wall inside the gap.
bool sees_victim(const Vec2& p) {
  if (p.x() >= kWallX) return true;
  const double y_at_wall = p.y() + (kVictim.y() - p.y()) * (kWallX - p.x()) / (kVictim.x() - p.x());
  return std::abs(y_at_wall) <= kGapHalf;
}

// Back and forth between y = -5 and 5 at 0.3 m/s along x = `x`: the position at sim time `t`.
Vec2 patrol(double x, double t) {
  const double span = 10.0, speed = 0.3;
  double d = std::fmod(t * speed, 2 * span);
  if (d > span) d = 2 * span - d;
  return Vec2(x, -5.0 + d);
}

struct Patrol {
  std::vector<Alert> raised;
  int glimpses = 0;  ///< times the victim came into view
  std::uint64_t held_off = 0;
};

// 10 Hz for `seconds`, the robot where `where(t)` puts it (nullopt: parked out of view), through
// the whole service with victim_spotted (`hold_off_s`) as the only recogniser.
Patrol run(double seconds, double hold_off_s, const std::function<Vec2(double)>& where) {
  InterventionConfig cfg;
  RecogniserConfig vs = test::config_of("victim_spotted");
  vs.hold_off_s = hold_off_s;
  cfg.recognisers = {vs};
  InterventionService s(cfg, nullptr);
  ServiceOutput out;
  Patrol r;
  bool was_visible = false;
  const Tick ticks = static_cast<Tick>(std::llround(seconds * 10));
  for (Tick k = 0; k < ticks; ++k) {
    const double t = static_cast<double>(k) * 0.1;
    const Vec2 p = where(t);
    FrameInput f;
    f.robot_id = "robot_1";
    f.tick = k;
    f.stamp = SimTime::from_seconds(t);
    f.pose = Pose2D{p.x(), p.y(), 0.0};
    s.on_frame(f, out);
    std::vector<ObjectOfInterest> objects;
    const bool visible = sees_victim(p);
    if (visible) {
      ObjectOfInterest o;
      o.position = kVictim;
      o.range = (kVictim - p).norm();
      o.bearing = std::atan2(kVictim.y() - p.y(), kVictim.x() - p.x());
      o.sightings = 3;
      objects.push_back(o);
    }
    r.glimpses += visible && !was_visible ? 1 : 0;
    was_visible = visible;
    s.on_candidates({"robot_1", k, objects}, out);
    s.on_command({"robot_1", k, Velocity{0.3, 0.0}}, out);
    for (std::size_t i = 0; i < out.alerts.size(); ++i)
      if (out.kinds[i] == AlertEventKind::kRaised) r.raised.push_back(out.alerts[i]);
    out.clear();
  }
  r.held_off = s.alerts().held_off();
  return r;
}

TEST(HoldOff, AVictimGlimpsedThroughANarrowGapFor5MinutesIsRaisedOnce) {
  const Patrol r = run(300.0, test::config_of("victim_spotted").hold_off_s, [](double t) { return patrol(1.0, t); });
  EXPECT_EQ(test::config_of("victim_spotted").hold_off_s, 60.0) << "the default";
  ASSERT_GE(r.glimpses, 8) << "the world is as described: the victim comes into view at every pass";
  EXPECT_EQ(r.raised.size(), 1u) << r.glimpses << " glimpses";
  EXPECT_EQ(r.held_off, static_cast<std::uint64_t>(r.glimpses - 1)) << "every later glimpse was held off";
  std::cout << "[ measured ] 5 min past the gap: " << r.glimpses << " glimpses, " << r.raised.size()
            << " alert(s) raised with the 60 s hold-off\n";
}

TEST(HoldOff, ControlWithoutTheHoldOffTheSameRunRaisesItAtEveryGlimpse) {
  const Patrol r = run(300.0, 0.0, [](double t) { return patrol(1.0, t); });
  EXPECT_GE(r.raised.size(), 7u) << "the issue's churn: raised, auto-resolved, raised again";
  EXPECT_EQ(r.raised.size(), static_cast<std::size_t>(r.glimpses));
  EXPECT_EQ(r.held_off, 0u);
  std::cout << "[ measured ] the same without the hold-off: " << r.raised.size() << " alerts\n";
}

TEST(HoldOff, ComingWithinClassificationRangeIsNewsAndRaisesItAgain) {
  // 150 s along x = 1 (always > 3 m away), then along x = 2.4 (within 3 m near the gap).
  const Patrol r = run(300.0, 60.0, [](double t) { return t < 150.0 ? patrol(1.0, t) : patrol(2.4, t); });
  ASSERT_EQ(r.raised.size(), 2u);
  auto range = [](const Alert& a) {
    for (const auto& e : a.evidence)
      if (e.name == "range_m") return e.value;
    return std::nan("");
  };
  EXPECT_GT(range(r.raised[0]), 3.0);
  EXPECT_LE(range(r.raised[1]), 3.0) << "the second is the news: close enough to classify";
  EXPECT_GE(r.raised[1].raised_at, SimTime::from_seconds(150.0));
}

TEST(HoldOff, AQuietHoldOffLetsTheSameConditionRaiseAgain) {
  // One pass past the gap, 90 s parked out of view (longer than the hold-off), then again.
  const Patrol r = run(160.0, 60.0, [](double t) {
    if (t < 20.0) return patrol(1.0, t);
    if (t < 110.0) return Vec2(1.0, 4.0);
    return patrol(1.0, t - 110.0);
  });
  EXPECT_EQ(r.raised.size(), 2u);
}

TEST(HoldOff, VictimSpottedJudgesAnotherObjectOrACloserOneAsNews) {
  const VictimSpottedRecogniser rec(ParamSet::defaults(VictimSpottedRecogniser::type_info().params));
  const std::vector<Evidence> before{{"x_m", 5.0}, {"y_m", 0.0}, {"range_m", 4.2}};
  auto now = [](double x, double y, double range) {
    Verdict v;
    v.active = true;
    v.evidence = {{"x_m", x}, {"y_m", y}, {"range_m", range}};
    return v;
  };
  EXPECT_FALSE(rec.changed(before, now(5.1, 0.1, 4.0))) << "the same object, still far";
  EXPECT_TRUE(rec.changed(before, now(8.0, 2.0, 4.0))) << "another object";
  EXPECT_TRUE(rec.changed(before, now(5.0, 0.0, 2.9))) << "now within classification range";
  EXPECT_FALSE(rec.changed({{"x_m", 5.0}, {"y_m", 0.0}, {"range_m", 2.0}}, now(5.0, 0.0, 2.5)))
      << "it was already within range";
}

TEST(HoldOff, TheHoldOffRunsOnAcrossARestartFromTheJournaledResolve) {
  AlertManager m;
  RecogniserConfig rc = test::config_of("victim_spotted");
  Alert resolved;
  resolved.id = 4;
  resolved.robot_id = "robot_1";
  resolved.recogniser = rc.name;
  resolved.kind = rc.type;
  resolved.state = AlertState::kResolved;
  resolved.resolved_by = "auto";
  resolved.resolved_at = SimTime::from_seconds(100.0);
  resolved.evidence = {{"x_m", 5.0}, {"y_m", 0.0}, {"range_m", 4.2}};
  m.restore({resolved}, 5);
  const VictimSpottedRecogniser rec(rc.params);
  Verdict same;
  same.active = true;
  same.evidence = resolved.evidence;
  std::vector<AlertEvent> events;
  for (Tick k = 1; k <= 5; ++k) m.update("robot_1", rc, RecogniserEffect::kRaise, same, 1000 + k, SimTime::from_seconds(130.0 + 0.1 * k), events, &rec);
  EXPECT_TRUE(events.empty()) << "30 s after the resolve: held off";
  for (Tick k = 1; k <= 5; ++k) m.update("robot_1", rc, RecogniserEffect::kRaise, Verdict{}, 1100 + k, SimTime::from_seconds(131.0 + 0.1 * k), events, &rec);
  for (Tick k = 1; k <= 5; ++k) m.update("robot_1", rc, RecogniserEffect::kRaise, same, 2000 + k, SimTime::from_seconds(161.0 + 0.1 * k), events, &rec);
  EXPECT_EQ(events.size(), 1u) << "61 s after the resolve, the condition having come back: raised";
}

}  // namespace
}  // namespace usar::intervention
