#include "trials/core/metrics.h"

#include <gtest/gtest.h>

namespace usar::trials {
namespace {

sim::World world() {
  sim::World w;
  w.width = 10;
  w.height = 10;
  w.obstacles = {{5, 5, 0.5, 0.5, 0}};
  w.victims = {{1, 101, Vec2(2, 2), true}, {2, 102, Vec2(8, 8), false}, {3, 103, Vec2(2, 8), true}};
  return w;
}

TEST(Metrics, TimeImmobileCountsOnlyCommandedTicksWithoutMotion) {
  const auto w = world();
  MetricsRecorder m(w, {});
  Pose2D p{1, 1, 0};
  m.on_robot_tick("r", p, 0.3, 0.1);
  for (int i = 0; i < 10; ++i) m.on_robot_tick("r", p, 0.3, 0.1);  // commanded, wedged: 1 s
  for (int i = 0; i < 10; ++i) m.on_robot_tick("r", p, 0.0, 0.1);  // not commanded: not immobile
  for (int i = 0; i < 10; ++i) {
    p.x += 0.03;
    m.on_robot_tick("r", p, 0.3, 0.1);  // moving
  }
  EXPECT_NEAR(m.sample(3).time_immobile_s, 1.0, 1e-9);
}

TEST(Metrics, VictimsAreCorrectOnlyWithTheRightLabel) {
  const auto w = world();
  MetricsRecorder m(w, {});
  auto s = m.sample(0);
  m.score_victims({{Vec2(2.2, 2.1), VictimLabel::kReal},
                   {Vec2(8, 8.3), VictimLabel::kReal},        // a negative labelled real
                   {Vec2(2, 8), VictimLabel::kUnknown},       // seen, not identified
                   {Vec2(5, 1), VictimLabel::kNegative}},     // nowhere near a victim
                  s);
  EXPECT_EQ(s.victims_correct, 1);
  EXPECT_EQ(s.real_correct, 1);
  EXPECT_EQ(s.negative_correct, 0);
  EXPECT_EQ(s.misclassified, 1);
}

// A row counts what the registry said at its tick, whatever arrived when: a record decided by
// then that came after the row, or a newer version that came before it, gives the same row.
TEST(Metrics, ARowIsScoredFromTheRegistryAsDecidedAtItsTick) {
  const auto w = world();
  MetricsRecorder m(w, {});
  RegistryHistory h;
  h.add(1, 50, {Vec2(2, 2), VictimLabel::kUnknown});  // victim 101 seen at tick 50
  h.add(1, 90, {Vec2(2, 2), VictimLabel::kReal});     // labelled real at tick 90
  h.add(2, 70, {Vec2(8, 8), VictimLabel::kReal});     // 102 (a negative) labelled real
  h.add(2, 70, {Vec2(8, 8), VictimLabel::kNegative}); // and relabelled in the same tick
  EXPECT_TRUE(h.as_of(49).empty());
  TrialSample s = m.sample(0);
  m.score_victims(h.as_of(60), s);
  EXPECT_EQ(s.victims_correct, 0);  // 101 only seen
  m.score_victims(h.as_of(70), s);
  EXPECT_EQ(s.victims_correct, 1);  // 102's later version of tick 70: negative, right
  EXPECT_EQ(s.negative_correct, 1);
  EXPECT_EQ(s.misclassified, 0);
  m.score_victims(h.as_of(89), s);
  EXPECT_EQ(s.real_correct, 0) << "the label of tick 90 counted at tick 89";
  m.score_victims(h.as_of(90), s);
  EXPECT_EQ(s.victims_correct, 2);
  EXPECT_EQ(s.real_correct, 1);
  // Arrival order does not matter across ticks: the label (tick 90) arriving before the first
  // sighting (tick 50) gives the same answers.
  RegistryHistory late;
  late.add(1, 90, {Vec2(2, 2), VictimLabel::kReal});
  late.add(1, 50, {Vec2(2, 2), VictimLabel::kUnknown});
  m.score_victims(late.as_of(60), s);
  EXPECT_EQ(s.victims_correct, 0);
  m.score_victims(late.as_of(95), s);
  EXPECT_EQ(s.victims_correct, 1);
}

// A row has the interaction counts as of its tick, whenever each version arrived.
TEST(Metrics, ARowHasTheInteractionCountsAsOfItsTick) {
  InteractionHistory h;
  TrialSample s;
  s.interactions = 99;
  h.apply_as_of(100, s);
  EXPECT_EQ(s.interactions, 0u) << "nothing counted yet";
  h.add(205, 3, {{"waypoint_add", 2}, {"select_robot", 1}});
  h.add(100, 1, {{"select_robot", 1}});  // arrived after the later version
  h.add(205, 4, {{"waypoint_add", 3}, {"select_robot", 1}});  // the same tick, written later
  h.apply_as_of(99, s);
  EXPECT_EQ(s.interactions, 0u);
  h.apply_as_of(100, s);
  EXPECT_EQ(s.interactions, 1u);
  EXPECT_EQ(s.interactions_by_kind.at("select_robot"), 1u);
  h.apply_as_of(204, s);
  EXPECT_EQ(s.interactions, 1u);
  h.apply_as_of(600, s);
  EXPECT_EQ(s.interactions, 4u);
  EXPECT_EQ(s.interactions_by_kind.at("waypoint_add"), 3u);
}

TEST(Metrics, CoverageGrowsWithWhatTheCamerasHaveSeen) {
  const auto w = world();
  MetricsRecorder m(w, {});
  EXPECT_EQ(m.sample(0).coverage, 0.0);
  m.on_robot_tick("r", {1, 1, 0.7}, 0, 0.1);
  const double a = m.coverage();
  EXPECT_GT(a, 0.0);
  m.on_robot_tick("r", {8, 2, 1.5}, 0, 0.1);
  EXPECT_GT(m.coverage(), a);
  EXPECT_LE(m.coverage(), 1.0);
}

TEST(Metrics, ThesisInteractionSubset) {
  TrialSample s;
  s.interactions_by_kind = {{"waypoint_add", 5}, {"waypoint_clear", 1}, {"select_robot", 9}, {"waypoint_gain", 2}};
  EXPECT_EQ(s.thesis_interactions(), 8u);
}

}  // namespace
}  // namespace usar::trials
