#include "sim_service/core/coverage.h"

#include <algorithm>
#include <cmath>

#include "common/core/cone_cull.h"
#include "sim_service/core/grid_rays.h"

namespace usar::sim {

bool segment_hits_box(const Vec2& a, const Vec2& b, const Box& box) {
  // Slab test in the box's frame.
  const double c = std::cos(box.theta), s = std::sin(box.theta);
  auto local = [&](const Vec2& p) {
    const double dx = p.x() - box.x, dy = p.y() - box.y;
    return Vec2(c * dx + s * dy, -s * dx + c * dy);
  };
  const Vec2 p = local(a), q = local(b);
  const Vec2 d = q - p;
  double t0 = 0.0, t1 = 1.0;
  const double half[2] = {box.width / 2, box.height / 2};
  for (int k = 0; k < 2; ++k) {
    const double pk = p[k], dk = d[k];
    if (std::abs(dk) < 1e-15) {
      if (pk < -half[k] || pk > half[k]) return false;
      continue;
    }
    double ta = (-half[k] - pk) / dk, tb = (half[k] - pk) / dk;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

namespace {

bool inside_box(const Vec2& pt, const Box& box) {
  const double c = std::cos(box.theta), s = std::sin(box.theta);
  const double dx = pt.x() - box.x, dy = pt.y() - box.y;
  return std::abs(c * dx + s * dy) <= box.width / 2 && std::abs(-s * dx + c * dy) <= box.height / 2;
}

}  // namespace

CoverageTracker::CoverageTracker(const World& world, Params p) : world_(world), p_(p) {
  nx_ = static_cast<int>(std::ceil(world.width / p_.cell_m));
  ny_ = static_cast<int>(std::ceil(world.height / p_.cell_m));
  state_.assign(static_cast<std::size_t>(nx_) * ny_, 0);
  // Obstacle cells: those whose centre lies inside some obstacle.
  for (const Box& b : world.obstacles) {
    const double r = 0.5 * std::hypot(b.width, b.height);
    const int x0 = std::max(0, static_cast<int>(std::floor((b.x - r) / p_.cell_m)));
    const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((b.x + r) / p_.cell_m)));
    const int y0 = std::max(0, static_cast<int>(std::floor((b.y - r) / p_.cell_m)));
    const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((b.y + r) / p_.cell_m)));
    for (int iy = y0; iy <= y1; ++iy)
      for (int ix = x0; ix <= x1; ++ix)
        if (inside_box(Vec2((ix + 0.5) * p_.cell_m, (iy + 0.5) * p_.cell_m), b))
          state_[static_cast<std::size_t>(iy) * nx_ + ix] = 2;
  }
  free_cells_ = static_cast<std::size_t>(std::count(state_.begin(), state_.end(), std::uint8_t{0}));
  rays_ = std::make_unique<GridRays>(world.obstacles, 0.4);
}

CoverageTracker::~CoverageTracker() = default;
CoverageTracker::CoverageTracker(CoverageTracker&&) noexcept = default;

CoverageTracker::CoverageTracker(const CoverageTracker& o)
    : world_(o.world_),
      p_(o.p_),
      nx_(o.nx_),
      ny_(o.ny_),
      state_(o.state_),
      free_cells_(o.free_cells_),
      covered_count_(o.covered_count_),
      rays_(std::make_unique<GridRays>(o.world_.obstacles, 0.4)) {}

void CoverageTracker::observe(const Pose2D& pose) {
  const double r = p_.range_m;
  const int x0 = std::max(0, static_cast<int>(std::floor((pose.x - r) / p_.cell_m)));
  const int x1 = std::min(nx_ - 1, static_cast<int>(std::floor((pose.x + r) / p_.cell_m)));
  const int y0 = std::max(0, static_cast<int>(std::floor((pose.y - r) / p_.cell_m)));
  const int y1 = std::min(ny_ - 1, static_cast<int>(std::floor((pose.y + r) / p_.cell_m)));
  const Vec2 eye = pose.position();
  const ConeCull cone(pose, p_.fov_rad / 2);
  for (int iy = y0; iy <= y1; ++iy)
    for (int ix = x0; ix <= x1; ++ix) {
      auto& cell = state_[static_cast<std::size_t>(iy) * nx_ + ix];
      if (cell != 0) continue;
      const Vec2 centre((ix + 0.5) * p_.cell_m, (iy + 0.5) * p_.cell_m);
      const double d = (centre - eye).norm();
      if (d > r) continue;
      if (d > 1e-9 && (cone.surely_outside(centre - eye, d) || std::abs(pose.bearing_to(centre)) > p_.fov_rad / 2))
        continue;
      // A free cell's centre is inside no obstacle, so it is seen iff no obstacle crosses the sight line.
      if (!rays_->line_of_sight(eye, centre)) continue;
      cell = 1;
      ++covered_count_;
    }
}

double CoverageTracker::coverage() const {
  return free_cells_ == 0 ? 0.0 : static_cast<double>(covered_count_) / static_cast<double>(free_cells_);
}

bool CoverageTracker::covered(const Vec2& p) const {
  const int ix = static_cast<int>(std::floor(p.x() / p_.cell_m)), iy = static_cast<int>(std::floor(p.y() / p_.cell_m));
  if (ix < 0 || iy < 0 || ix >= nx_ || iy >= ny_) return false;
  return state_[static_cast<std::size_t>(iy) * nx_ + ix] == 1;
}

}  // namespace usar::sim
