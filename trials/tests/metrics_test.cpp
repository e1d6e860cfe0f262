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
  m.set_registry({{Vec2(2.2, 2.1), bridge::VictimLabel::kReal},
                  {Vec2(8, 8.3), bridge::VictimLabel::kReal},        // a negative labelled real
                  {Vec2(2, 8), bridge::VictimLabel::kUnknown},       // seen, not identified
                  {Vec2(5, 1), bridge::VictimLabel::kNegative}});    // nowhere near a victim
  const auto s = m.sample(0);
  EXPECT_EQ(s.victims_correct, 1);
  EXPECT_EQ(s.real_correct, 1);
  EXPECT_EQ(s.negative_correct, 0);
  EXPECT_EQ(s.misclassified, 1);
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
