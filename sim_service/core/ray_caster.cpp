#include "sim_service/core/ray_caster.h"

#include "sim_service/core/bullet_rays.h"
#include "sim_service/core/grid_rays.h"

namespace usar::sim {

std::vector<Box> static_boxes(const World& w) {
  std::vector<Box> out = arena_walls(w);
  out.insert(out.end(), w.obstacles.begin(), w.obstacles.end());
  return out;
}

std::unique_ptr<RayCaster> make_ray_caster(RayBackend backend, const std::vector<Box>& statics, double robot_size) {
  if (backend == RayBackend::kBullet) return std::make_unique<BulletRays>(statics, robot_size);
  return std::make_unique<GridRays>(statics, robot_size);
}

}  // namespace usar::sim
