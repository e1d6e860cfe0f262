#include "sim_service/core/generator.h"

#include <cmath>
#include <string>

#include "common/core/rng.h"

namespace usar::sim {
namespace {

double dist(const Vec2& a, const Vec2& b) { return (a - b).norm(); }

}  // namespace

World generate_world(const GeneratorConfig& cfg) {
  World w;
  w.seed = cfg.seed;
  w.width = cfg.width_m;
  w.height = cfg.height_m;
  w.name = "generated_s" + std::to_string(cfg.seed) + "_c" + std::to_string(static_cast<int>(std::lround(cfg.obstacle_coverage * 100)));
  Rng rng(cfg.seed);
  const double s = cfg.obstacle_size_m;
  const double cell_area = s * s;
  const double target_area = cfg.obstacle_coverage * w.width * w.height;
  const int target = static_cast<int>(std::lround(target_area / cell_area));
  int attempts = 0;
  while (static_cast<int>(w.obstacles.size()) < target) {
    if (++attempts > 200000)
      throw GenerationError("could not place " + std::to_string(target) + " obstacles with " +
                            std::to_string(cfg.spacing_obstacle_obstacle_m) + " m spacing (placed " +
                            std::to_string(w.obstacles.size()) + ")");
    const Vec2 c(rng.uniform(s / 2, w.width - s / 2), rng.uniform(s / 2, w.height - s / 2));
    bool ok = true;
    for (const auto& o : w.obstacles)
      if (dist(c, {o.x, o.y}) < cfg.spacing_obstacle_obstacle_m) {
        ok = false;
        break;
      }
    if (ok) w.obstacles.push_back({c.x(), c.y(), s, s, 0.0});
  }
  auto clear_of_obstacles = [&](const Vec2& p, double d) {
    for (const auto& o : w.obstacles)
      if (dist(p, {o.x, o.y}) < d) return false;
    return true;
  };
  std::uint32_t next_id = 1;
  const int victims = cfg.real_victims + cfg.negative_victims;
  attempts = 0;
  while (static_cast<int>(w.victims.size()) < victims) {
    if (++attempts > 200000) throw GenerationError("could not place " + std::to_string(victims) + " victims");
    const Vec2 p(rng.uniform(0.3, w.width - 0.3), rng.uniform(0.3, w.height - 0.3));
    if (!clear_of_obstacles(p, cfg.spacing_victim_obstacle_m)) continue;
    bool ok = true;
    for (const auto& v : w.victims)
      if (dist(p, v.position) < cfg.spacing_victim_victim_m) ok = false;
    if (!ok) continue;
    const bool real = static_cast<int>(w.victims.size()) < cfg.real_victims;
    w.victims.push_back({next_id, 100 + next_id, p, real});
    ++next_id;
  }
  attempts = 0;
  while (static_cast<int>(w.robots.size()) < cfg.robots) {
    if (++attempts > 200000) throw GenerationError("could not place " + std::to_string(cfg.robots) + " robots");
    const Vec2 p(rng.uniform(0.5, w.width - 0.5), rng.uniform(0.5, w.height - 0.5));
    if (!clear_of_obstacles(p, cfg.spacing_robot_obstacle_m)) continue;
    bool ok = true;
    for (const auto& r : w.robots)
      if (dist(p, r.pose.position()) < 1.0) ok = false;
    if (!ok) continue;
    w.robots.push_back({"robot_" + std::to_string(w.robots.size() + 1), Pose2D{p.x(), p.y(), rng.uniform(-kPi, kPi)}});
  }
  return w;
}

}  // namespace usar::sim
