// Environment difficulty (thesis 5.3.3) on worlds built by hand, where the
// right answer is known, and the thesis's trial-set selection (5.4).
#include <gtest/gtest.h>

#include "sim_service/core/difficulty.h"
#include "sim_service/core/generator.h"
#include "sim_service/core/trial_selection.h"

namespace usar::sim {
namespace {

World empty(double size = 12.0) {
  World w;
  w.width = w.height = size;
  w.robots.push_back({"robot_1", {1.5, 1.5, 0.0}});
  return w;
}

/// A row of touching 0.5 m obstacles from (x0, y0) along +x (dx = 1) or +y (dx = 0), n long.
void wall(World& w, double x0, double y0, int n, bool along_x) {
  for (int i = 0; i < n; ++i)
    w.obstacles.push_back({x0 + (along_x ? i * 0.5 : 0.0), y0 + (along_x ? 0.0 : i * 0.5), 0.5, 0.5, 0.0});
}

TEST(LocalMinima, OpenSpaceHasNone) {
  World w = empty();
  w.victims.push_back({1, 101, {9.0, 9.0}, true});
  const DifficultyReport r = evaluate_difficulty(w);
  EXPECT_EQ(r.local_minima, 0);
  EXPECT_DOUBLE_EQ(r.trapped_fraction, 0.0);
  EXPECT_NEAR(r.reachable_fraction, 1.0, 1e-12);
}

TEST(LocalMinima, AConcavePocketFacingTheGoalIsATrap) {
  // A U open towards the robot's side, the victim behind its closed end: a
  // point robot descending the field from inside the U is held at its bottom.
  World w = empty();
  wall(w, 6.0, 4.0, 9, false);  // the bottom of the U at x = 6, y = 4 .. 8
  wall(w, 3.5, 4.0, 5, true);   // its arms, y = 4 and y = 8, x = 3.5 .. 5.5
  wall(w, 3.5, 8.0, 5, true);
  w.victims.push_back({1, 101, {9.5, 6.0}, true});
  const DifficultyReport r = evaluate_difficulty(w);
  ASSERT_GE(r.local_minima, 1);
  bool inside = false;
  for (const Vec2& m : r.minima) inside = inside || (m.x() > 3.5 && m.x() < 6.0 && m.y() > 4.0 && m.y() < 8.0);
  EXPECT_TRUE(inside) << "the trap is inside the U";
  EXPECT_GT(r.trapped_fraction, 0.0);
  // Turned around (open towards the victim) the U holds no trap inside; behind
  // its closed back, which faces away from the victim, a point robot is held
  // (the classic potential-field trap behind a wall across the goal direction).
  World open = empty();
  wall(open, 3.5, 4.0, 9, false);
  wall(open, 4.0, 4.0, 5, true);
  wall(open, 4.0, 8.0, 5, true);
  open.victims.push_back({1, 101, {9.5, 6.0}, true});
  const DifficultyReport turned = evaluate_difficulty(open);
  for (const Vec2& m : turned.minima) EXPECT_FALSE(m.x() > 3.5 && m.x() < 6.5 && m.y() > 4.0 && m.y() < 8.0);
  ASSERT_EQ(turned.local_minima, 1);
  EXPECT_LT(turned.minima[0].x(), 3.5);
  EXPECT_NEAR(turned.minima[0].y(), 6.0, 0.3);
}

TEST(Heuristics, AVoidWhoseOpeningIsBlockedIsInaccessible) {
  GeneratorConfig g;
  g.seed = 1;
  World w = generate_world(g);
  const DifficultyReport before = evaluate_difficulty(w);
  ASSERT_FALSE(w.voids.empty());
  // Close every opening of void 0 with obstacles: it becomes inaccessible.
  for (const Opening& o : w.voids[0].openings) {
    const Vec2 d = (o.b - o.a) / (o.b - o.a).norm();
    for (double t = 0.25; t < (o.b - o.a).norm(); t += 0.5) {
      const Vec2 p = o.a + d * t;
      w.obstacles.push_back({p.x(), p.y(), 0.5, 0.5, 0.0});
    }
  }
  const DifficultyReport after = evaluate_difficulty(w);
  EXPECT_EQ(after.inaccessible_voids, before.inaccessible_voids + 1);
}

TEST(Heuristics, NarrowPassagesAreGapsARobotFitsThroughButBarely) {
  World w = empty();
  w.obstacles.push_back({5.0, 5.0, 0.5, 0.5, 0.0});
  w.obstacles.push_back({5.0, 5.85, 0.5, 0.5, 0.0});  // 0.35 m gap: the robot does not fit, not a passage
  w.obstacles.push_back({8.0, 5.0, 0.5, 0.5, 0.0});
  w.obstacles.push_back({8.0, 5.7 + 0.5, 0.5, 0.5, 0.0});  // 0.7 m gap: a narrow passage
  w.obstacles.push_back({3.0, 9.0, 0.5, 0.5, 0.0});
  w.obstacles.push_back({3.0, 9.0 + 1.6, 0.5, 0.5, 0.0});  // 1.1 m gap: wide enough
  const DifficultyReport r = evaluate_difficulty(w);
  EXPECT_EQ(r.narrow_passages, 1);
  EXPECT_EQ(r.narrow_gaps, 1);
  // Two facing walls 0.6 m apart form one corridor, however many gaps it has.
  World corridor = empty();
  wall(corridor, 3.0, 5.0, 8, true);
  wall(corridor, 3.0, 6.1, 8, true);
  const DifficultyReport c = evaluate_difficulty(corridor);
  EXPECT_EQ(c.narrow_passages, 1);
  EXPECT_GE(c.narrow_gaps, 8);
}

TEST(Heuristics, ClusteringIsHigherWhenObstaclesBunchTogether) {
  World spread = empty(16.0), bunched = empty(16.0);
  for (int i = 0; i < 4; ++i)
    for (int j = 0; j < 4; ++j) {
      spread.obstacles.push_back({2.0 + 4.0 * i, 2.0 + 4.0 * j, 0.5, 0.5, 0.0});
      bunched.obstacles.push_back({10.0 + 0.6 * i, 10.0 + 0.6 * j, 0.5, 0.5, 0.0});
    }
  const double a = evaluate_difficulty(spread).clustering, b = evaluate_difficulty(bunched).clustering;
  EXPECT_NEAR(a, 0.0, 1e-9) << "one obstacle in every 4 m square";
  EXPECT_GT(b, 2.0);
}

TEST(Difficulty, GrowsWithObstacleCoverage) {
  double minima[2] = {0, 0};
  for (int k = 0; k < 2; ++k)
    for (std::uint32_t seed = 1; seed <= 5; ++seed) {
      GeneratorConfig g;
      g.seed = seed;
      g.obstacle_coverage = k == 0 ? 0.05 : 0.20;
      minima[k] += evaluate_difficulty(generate_world(g)).local_minima;
    }
  EXPECT_GT(minima[1], 2 * minima[0]);
}

CandidateWorld candidate(std::uint32_t seed, int minima, int inaccessible, int narrow, double clustering) {
  CandidateWorld c;
  c.seed = seed;
  c.generated = true;
  c.difficulty.local_minima = minima;
  c.difficulty.inaccessible_voids = inaccessible;
  c.difficulty.narrow_passages = narrow;
  c.difficulty.clustering = clustering;
  return c;
}

TEST(TrialSelection, MedianBandThenHeuristics) {
  std::vector<CandidateWorld> c;
  c.push_back(candidate(1, 10, 0, 3, 0.5));
  c.push_back(candidate(2, 11, 1, 0, 0.5));  // in the band, but an inaccessible void
  c.push_back(candidate(3, 9, 0, 1, 0.9));
  c.push_back(candidate(4, 30, 0, 0, 0.1));  // an outlier: far from the median
  c.push_back(candidate(5, 10, 0, 1, 0.4));
  c.push_back(candidate(6, 12, 0, 5, 0.2));
  c.push_back(candidate(7, 2, 0, 0, 0.1));   // an outlier
  CandidateWorld failed;
  failed.seed = 8;
  failed.error = "no room";
  c.push_back(failed);
  const Selection s = select_trial_set(c, {3, 2});
  EXPECT_DOUBLE_EQ(s.median, 10.0);
  EXPECT_EQ(s.low, 8);
  EXPECT_EQ(s.high, 12);
  ASSERT_EQ(s.chosen.size(), 3u);
  EXPECT_EQ(c[s.chosen[0]].seed, 5u);  // 1 narrow passage, clustering 0.4
  EXPECT_EQ(c[s.chosen[1]].seed, 3u);  // 1 narrow passage, clustering 0.9
  EXPECT_EQ(c[s.chosen[2]].seed, 1u);  // 3 narrow passages
  EXPECT_EQ(s.decisions[3].verdict, Verdict::kOutsideBand);
  EXPECT_EQ(s.decisions[6].verdict, Verdict::kOutsideBand);
  EXPECT_NE(s.decisions[3].reason.find("outside 8..12"), std::string::npos) << s.decisions[3].reason;
  EXPECT_EQ(s.decisions[1].verdict, Verdict::kRejectedByHeuristics);
  EXPECT_NE(s.decisions[1].reason.find("inaccessible"), std::string::npos) << s.decisions[1].reason;
  EXPECT_EQ(s.decisions[5].verdict, Verdict::kRejectedByHeuristics);
  EXPECT_NE(s.decisions[5].reason.find("narrow"), std::string::npos) << s.decisions[5].reason;
  EXPECT_EQ(s.decisions[7].verdict, Verdict::kFailed);
}

TEST(TrialSelection, WidensTheBandWhenTooFewWorldsFallInIt) {
  std::vector<CandidateWorld> c;
  for (int m : {0, 5, 10, 15, 20}) c.push_back(candidate(static_cast<std::uint32_t>(m), m, 0, 0, 0.0));
  const Selection s = select_trial_set(c, {3, 2});
  EXPECT_EQ(s.band, 5);  // 10 +/- 5 holds three worlds
  EXPECT_EQ(s.chosen.size(), 3u);
}

}  // namespace
}  // namespace usar::sim
