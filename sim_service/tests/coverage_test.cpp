// The ground-truth coverage metric (CoverageTracker) against its definition,
// computed the slow way: every free cell within range and field of view whose
// centre the robot's centre sees past every obstacle.
#include <gtest/gtest.h>

#include <cmath>

#include "common/core/rng.h"
#include "sim_service/core/coverage.h"
#include "sim_service/core/generator.h"

namespace usar::sim {
namespace {

TEST(Coverage, EqualsItsDefinitionCellByCell) {
  for (const double c : {0.05, 0.20}) {
    GeneratorConfig g;
    g.seed = 9;
    g.obstacle_coverage = c;
    const World w = generate_world(g);
    const CoverageTracker::Params params;
    CoverageTracker tracker(w, params);
    std::vector<Pose2D> seen_from;
    Rng rng(4);
    for (int k = 0; k < 80; ++k) {
      const Pose2D p{rng.uniform(0.5, 19.5), rng.uniform(0.5, 19.5), rng.uniform(-kPi, kPi)};
      tracker.observe(p);
      seen_from.push_back(p);
    }
    std::size_t free = 0, covered = 0;
    const int n = static_cast<int>(std::ceil(w.width / params.cell_m));
    for (int iy = 0; iy < n; ++iy)
      for (int ix = 0; ix < n; ++ix) {
        const Vec2 centre((ix + 0.5) * params.cell_m, (iy + 0.5) * params.cell_m);
        bool obstacle = false;
        for (const Box& b : w.obstacles) {
          const double cs = std::cos(b.theta), sn = std::sin(b.theta);
          const double dx = centre.x() - b.x, dy = centre.y() - b.y;
          obstacle = obstacle || (std::abs(cs * dx + sn * dy) <= b.width / 2 && std::abs(-sn * dx + cs * dy) <= b.height / 2);
        }
        if (obstacle) {
          EXPECT_FALSE(tracker.covered(centre));
          continue;
        }
        ++free;
        bool seen = false;
        for (const Pose2D& p : seen_from) {
          const double d = (centre - p.position()).norm();
          if (d > params.range_m || std::abs(p.bearing_to(centre)) > params.fov_rad / 2) continue;
          bool clear = true;
          for (const Box& b : w.obstacles) clear = clear && !segment_hits_box(p.position(), centre, b);
          if (clear) {
            seen = true;
            break;
          }
        }
        covered += seen ? 1 : 0;
        ASSERT_EQ(tracker.covered(centre), seen) << "cell (" << ix << ", " << iy << ")";
      }
    EXPECT_EQ(tracker.free_cells(), free);
    EXPECT_EQ(tracker.covered_cells(), covered);
    EXPECT_GT(covered, free / 4);
  }
}

TEST(Coverage, CopiesAreIndependent) {
  const World w = generate_world(GeneratorConfig{});
  CoverageTracker a(w, CoverageTracker::Params{});
  Pose2D p = w.robots[0].pose;  // a free start pose
  a.observe(p);
  ASSERT_GT(a.covered_cells(), 0u);
  CoverageTracker b = a;
  EXPECT_EQ(b.covered_cells(), a.covered_cells());
  p.theta += kPi;
  b.observe(p);
  EXPECT_GT(b.covered_cells(), a.covered_cells());
  EXPECT_GT(b.coverage(), a.coverage());
}

}  // namespace
}  // namespace usar::sim
