#include "sim_service/core/world.h"

#include <algorithm>
#include <cmath>

namespace usar::sim {

double World::obstacle_coverage() const {
  if (width <= 0 || height <= 0) return 0.0;
  const double cell = 0.01;
  const int nx = static_cast<int>(std::ceil(width / cell));
  const int ny = static_cast<int>(std::ceil(height / cell));
  std::vector<std::uint8_t> covered(static_cast<std::size_t>(nx) * ny, 0);
  for (const Box& b : obstacles) {
    const double c = std::cos(b.theta), s = std::sin(b.theta);
    const double ex = 0.5 * (std::abs(c) * b.width + std::abs(s) * b.height);
    const double ey = 0.5 * (std::abs(s) * b.width + std::abs(c) * b.height);
    const int x0 = std::max(0, static_cast<int>(std::floor((b.x - ex) / cell)));
    const int x1 = std::min(nx - 1, static_cast<int>(std::ceil((b.x + ex) / cell)));
    const int y0 = std::max(0, static_cast<int>(std::floor((b.y - ey) / cell)));
    const int y1 = std::min(ny - 1, static_cast<int>(std::ceil((b.y + ey) / cell)));
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix) {
        const double px = (ix + 0.5) * cell - b.x, py = (iy + 0.5) * cell - b.y;
        const double lx = c * px + s * py, ly = -s * px + c * py;
        if (std::abs(lx) <= 0.5 * b.width && std::abs(ly) <= 0.5 * b.height)
          covered[static_cast<std::size_t>(iy) * nx + ix] = 1;
      }
  }
  const auto n = std::count(covered.begin(), covered.end(), std::uint8_t{1});
  return static_cast<double>(n) / static_cast<double>(covered.size());
}

std::vector<Box> arena_walls(const World& w, double t) {
  return {
      {w.width / 2, -t / 2, w.width + 2 * t, t, 0.0},
      {w.width / 2, w.height + t / 2, w.width + 2 * t, t, 0.0},
      {-t / 2, w.height / 2, t, w.height, 0.0},
      {w.width + t / 2, w.height / 2, t, w.height, 0.0},
  };
}

}  // namespace usar::sim
