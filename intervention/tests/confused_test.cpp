// confused recogniser: what counts as sensing a landmark, thresholds, window, hysteresis.
#include <gtest/gtest.h>

#include "intervention/core/recognisers/confused.h"
#include "intervention/tests/recording.h"

namespace usar::intervention {
namespace {

using test::config_of;
using test::load_cycles;
using test::replay;
using test::Sequence;

// A robot that sees beacon `id` for `in_view` cycles, then not for `away` cycles, `visits` times.
std::vector<MemoryCycle> visiting(std::uint32_t id, int visits, int in_view, int away, int tail = 0) {
  Sequence s;
  for (int v = 0; v < visits; ++v) {
    for (int i = 0; i < in_view; ++i) s.cycle({0.2, 0.5}, {0.2, 0.5}, NAN, {id});
    for (int i = 0; i < away; ++i) s.cycle({0.2, 0.5}, {0.2, 0.5});
  }
  for (int i = 0; i < tail; ++i) s.cycle({0.2, 0.5}, {0.2, 0.5});
  return s.cycles();
}

TEST(Confused, RecordedRobotPassingALandmarkTwiceHasVisitedItTwiceAndIsNotConfused) {
  const auto cycles = load_cycles(test::data_file("corner_run.csv"), "robot_3");
  int sightings = 0;
  for (const auto& c : cycles) sightings += static_cast<int>(c.fiducials.size());
  ASSERT_GT(sightings, 60) << "two passes, tens of cycles with the beacon in view each";
  PerceptionMemory m("robot_3");
  for (const auto& c : cycles) m.push(c);
  ASSERT_EQ(m.landmarks().landmarks().count(7), 1u);
  const LandmarkVisits v = count_visits(7, m.landmarks().landmarks().at(7), SimTime::from_seconds(5),
                                        m.newest().stamp - SimTime::from_seconds(300));
  EXPECT_EQ(v.total, 2u) << "a pass is one visit, not one per cycle";
  EXPECT_EQ(v.in_window, 2u);
  EXPECT_EQ(replay(config_of("confused"), cycles).active_count(), 0);
  // Twice is more than once: a profile that tolerates one visit would see it.
  const auto strict = replay(config_of("confused", {{"window_threshold", 1}}), cycles);
  EXPECT_GT(strict.active_count(), 0);
  EXPECT_EQ(strict.of(AlertEventKind::kRaised).size(), 1u);
}

TEST(Confused, ComingBackTooOftenWithinTheWindowRaises) {
  // 21 visits, one every 8 s (2 s in view, 6 s away): more than 20 in 5 minutes.
  const auto r = replay(config_of("confused"), visiting(7, 21, 20, 60));
  ASSERT_EQ(r.of(AlertEventKind::kRaised).size(), 1u);
  const Alert& a = r.of(AlertEventKind::kRaised)[0]->alert;
  EXPECT_EQ(a.raised_tick, 20u * 80u) << "on the 21st visit";
  EXPECT_NE(a.message.find("landmark 7"), std::string::npos) << a.message;
  EXPECT_NE(a.message.find("21 visits"), std::string::npos) << a.message;
}

TEST(Confused, ExactlyAtTheThresholdIsNotConfused) {
  EXPECT_EQ(replay(config_of("confused"), visiting(7, 20, 20, 60)).active_count(), 0) << "20 is not more than 20";
}

TEST(Confused, FlickerWithinTheRevisitGapIsOneVisit) {
  // In view 1 s, out 2 s (< 5 s revisit gap), 40 times: one long visit.
  const auto cycles = visiting(7, 40, 10, 20);
  const auto r = replay(config_of("confused"), cycles);
  EXPECT_EQ(r.active_count(), 0);
  PerceptionMemory m;
  for (const auto& c : cycles) m.push(c);
  EXPECT_EQ(count_visits(7, m.landmarks().landmarks().at(7), SimTime::from_seconds(5), SimTime{}).total, 1u);
  EXPECT_EQ(count_visits(7, m.landmarks().landmarks().at(7), SimTime::from_seconds(1), SimTime{}).total, 40u)
      << "with a 1 s revisit gap each return counts";
}

TEST(Confused, ClearsWhenOldVisitsLeaveTheWindow) {
  // 6 visits 8 s apart, then none: once the window has passed the first one, 5 remain.
  auto cfg = config_of("confused", {{"window_s", 60}, {"window_threshold", 5}});
  const auto r = replay(cfg, visiting(7, 6, 20, 60, 700));
  ASSERT_EQ(r.of(AlertEventKind::kRaised).size(), 1u);
  ASSERT_EQ(r.of(AlertEventKind::kResolved).size(), 1u);
  EXPECT_EQ(r.of(AlertEventKind::kRaised)[0]->alert.raised_tick, 400u) << "the 6th visit";
  // The first visit (tick 0) leaves the 60 s window at tick 601; 50 cycles of absence later it clears.
  EXPECT_NEAR(r.of(AlertEventKind::kResolved)[0]->at.seconds(), 65.0, 1e-9);
}

TEST(Confused, TooManyVisitsInTotalRaisesEvenWhenSpreadOut) {
  auto cfg = config_of("confused", {{"total_threshold", 10}, {"window_s", 10}});
  // One visit every 12 s (1 s in view): never more than one within 10 s, 11 in total.
  const auto r = replay(cfg, visiting(3, 11, 10, 110));
  ASSERT_EQ(r.of(AlertEventKind::kRaised).size(), 1u);
  EXPECT_EQ(r.of(AlertEventKind::kRaised)[0]->alert.raised_tick, 10u * 120u);
  EXPECT_EQ(replay(cfg, visiting(3, 10, 10, 110)).active_count(), 0);
}

TEST(Confused, DifferentLandmarksAreCountedApart) {
  Sequence s;
  for (int v = 0; v < 15; ++v) {
    for (int i = 0; i < 10; ++i) s.cycle({0.2, 0.5}, {0.2, 0.5}, NAN, {1});
    for (int i = 0; i < 60; ++i) s.cycle({0.2, 0.5}, {0.2, 0.5});
    for (int i = 0; i < 10; ++i) s.cycle({0.2, 0.5}, {0.2, 0.5}, NAN, {2});
    for (int i = 0; i < 60; ++i) s.cycle({0.2, 0.5}, {0.2, 0.5});
  }
  EXPECT_EQ(replay(config_of("confused"), s.cycles()).active_count(), 0) << "15 + 15 visits of two landmarks";
}

}  // namespace
}  // namespace usar::intervention
