#include "sim_service/core/grid_rays.h"

#include <algorithm>
#include <cmath>
#include <limits>

#include "sim_service/core/box_geometry.h"

namespace usar::sim {
namespace {

constexpr double kTwoPi = 2.0 * kPi;
constexpr double kInf = std::numeric_limits<double>::infinity();

/// atan2 within 1e-5 rad (a minimax polynomial); only used to bound which beams
/// a box can reach, with a margin of a whole beam, never for a range.
double fast_atan2(double y, double x) {
  const double ax = std::abs(x), ay = std::abs(y);
  const double mx = std::max(ax, ay);
  if (mx == 0.0) return 0.0;
  const double a = std::min(ax, ay) / mx;
  const double s = a * a;
  double r = a * (0.99997726 + s * (-0.33262347 + s * (0.19354346 + s * (-0.11643287 + s * (0.05265332 + s * -0.01172120)))));
  if (ay > ax) r = kPi / 2 - r;
  if (x < 0) r = kPi - r;
  return y < 0 ? -r : r;
}

/// 1/v, with exact zeros replaced by a tiny value so slab arithmetic stays finite.
double safe_inverse(double v) {
  if (v == 0.0) v = 1e-300;
  return 1.0 / v;
}

}  // namespace

namespace {

/// Splits boxes longer than `piece` along their long axis into touching pieces
/// at most `piece` long: the union is the same solid (a ray enters it where it
/// enters the original), but a long arena wall no longer spans every beam.
std::vector<Box> split_long_boxes(const std::vector<Box>& in, double piece) {
  std::vector<Box> out;
  for (const Box& b : in) {
    const bool along_x = b.width >= b.height;
    const double length = along_x ? b.width : b.height;
    const int n = std::max(1, static_cast<int>(std::ceil(length / piece - 1e-9)));
    if (n == 1) {
      out.push_back(b);
      continue;
    }
    const double c = std::cos(b.theta), s = std::sin(b.theta);
    const Vec2 axis = along_x ? Vec2(c, s) : Vec2(-s, c);
    const double step = length / n;
    for (int i = 0; i < n; ++i) {
      const double offset = -length / 2 + (i + 0.5) * step;
      Box p = b;
      p.x = b.x + axis.x() * offset;
      p.y = b.y + axis.y() * offset;
      (along_x ? p.width : p.height) = step;
      out.push_back(p);
    }
  }
  return out;
}

}  // namespace

GridRays::GridRays(const std::vector<Box>& input, double robot_size, double cell)
    : cell_(cell), gx0_(0.0), gy0_(0.0), nx_(1), ny_(1), robot_half_(robot_size / 2) {
  const std::vector<Box> statics = split_long_boxes(input, cell);
  Aabb extent{0, 0, 1, 1};
  bool first = true;
  for (const Box& b : statics) {
    const Aabb a = box_aabb(b);
    if (first) {
      extent = a;
      first = false;
    }
    extent.x0 = std::min(extent.x0, a.x0);
    extent.y0 = std::min(extent.y0, a.y0);
    extent.x1 = std::max(extent.x1, a.x1);
    extent.y1 = std::max(extent.y1, a.y1);
    SBox s;
    s.x = b.x;
    s.y = b.y;
    s.hx = b.width / 2;
    s.hy = b.height / 2;
    s.c = std::cos(b.theta);
    s.s = std::sin(b.theta);
    s.r = std::hypot(s.hx, s.hy);
    s.aligned = b.theta == 0.0;
    boxes_.push_back(s);
  }
  gx0_ = extent.x0 - cell_;
  gy0_ = extent.y0 - cell_;
  nx_ = static_cast<int>(std::ceil((extent.x1 - gx0_) / cell_)) + 1;
  ny_ = static_cast<int>(std::ceil((extent.y1 - gy0_) / cell_)) + 1;
  cell_start_.assign(static_cast<std::size_t>(nx_) * ny_ + 1, 0);
  auto cells_of = [&](const Box& b, auto&& f) {
    const Aabb a = box_aabb(b);
    const int ix0 = static_cast<int>(std::floor((a.x0 - gx0_) / cell_));
    const int ix1 = static_cast<int>(std::floor((a.x1 - gx0_) / cell_));
    const int iy0 = static_cast<int>(std::floor((a.y0 - gy0_) / cell_));
    const int iy1 = static_cast<int>(std::floor((a.y1 - gy0_) / cell_));
    for (int iy = iy0; iy <= iy1; ++iy)
      for (int ix = ix0; ix <= ix1; ++ix) f(static_cast<std::size_t>(iy) * nx_ + ix);
  };
  for (const Box& b : statics) cells_of(b, [&](std::size_t c) { ++cell_start_[c + 1]; });
  for (std::size_t c = 1; c < cell_start_.size(); ++c) cell_start_[c] += cell_start_[c - 1];
  cell_items_.resize(cell_start_.back());
  std::vector<std::uint32_t> fill(cell_start_.begin(), cell_start_.end() - 1);
  for (std::size_t i = 0; i < statics.size(); ++i)
    cells_of(statics[i], [&](std::size_t c) { cell_items_[fill[c]++] = static_cast<std::uint32_t>(i); });
  stamp_.assign(boxes_.size(), 0);
}

void GridRays::set_robots(const std::vector<Pose2D>& poses) {
  robots_.resize(poses.size());
  robot_points_.resize(poses.size());
  for (std::size_t i = 0; i < poses.size(); ++i) {
    SBox& s = robots_[i];
    s.x = poses[i].x;
    s.y = poses[i].y;
    s.hx = s.hy = robot_half_;
    s.c = std::cos(poses[i].theta);
    s.s = std::sin(poses[i].theta);
    s.r = robot_half_ * std::sqrt(2.0);
    s.aligned = poses[i].theta == 0.0;
    robot_points_[i] = poses[i].position();
  }
  robot_grid_.build(robot_points_, 4.0);
}

void GridRays::prepare_pattern(const BeamPattern& beams) {
  if (beams.count == pattern_.count && beams.angle_min == pattern_.angle_min &&
      beams.increment == pattern_.increment && beams.range == pattern_.range)
    return;
  pattern_ = beams;
  const auto n = static_cast<std::size_t>(std::max(beams.count, 0));
  rel_c_.resize(n);
  rel_s_.resize(n);
  for (std::size_t k = 0; k < n; ++k) {
    const double a = beams.angle_min + beams.increment * static_cast<double>(k);
    rel_c_[k] = std::cos(a);
    rel_s_[k] = std::sin(a);
  }
  dir_x_.resize(n);
  dir_y_.resize(n);
  inv_x_.resize(n);
  inv_y_.resize(n);
  depth_.resize(n);
  if (spiral_range_ != beams.range) {
    spiral_range_ = beams.range;
    spiral_.clear();
    const int reach = static_cast<int>(std::ceil(beams.range / cell_)) + 1;
    for (int dy = -reach; dy <= reach; ++dy)
      for (int dx = -reach; dx <= reach; ++dx) {
        const double lx = std::max(0, std::abs(dx) - 1), ly = std::max(0, std::abs(dy) - 1);
        const double lb = cell_ * std::hypot(lx, ly);
        if (lb <= beams.range) spiral_.push_back({dx, dy, lb});
      }
    std::stable_sort(spiral_.begin(), spiral_.end(),
                     [](const Offset& a, const Offset& b) { return a.lower_bound < b.lower_bound; });
  }
}

void GridRays::project(const SBox& b, const Vec2& o, const BeamPattern& beams) {
  const double vx = b.x - o.x(), vy = b.y - o.y();
  const double d2 = vx * vx + vy * vy;
  const double reach = beams.range + b.r;
  if (d2 > reach * reach) return;
  const int n = beams.count;
  int ranges[3][2];
  int nranges = 0;
  double near = 0.0;
  if (d2 <= b.r * b.r) {
    ranges[0][0] = 0;
    ranges[0][1] = n - 1;
    nranges = 1;
  } else {
    const double d = std::sqrt(d2);
    near = d - b.r;
    // A box whose centre is more than its circumradius behind the field of view's half-plane is unseen.
    if (half_plane_ && vx * view_x_ + vy * view_y_ < -b.r) return;
    // Bearing of the box from the field of view's centre, in [-pi, pi).
    double phi = fast_atan2(vy, vx) - view_angle_;
    phi -= kTwoPi * std::floor((phi + kPi) / kTwoPi);
    // Half the angle the circumcircle subtends, bounded above by tan(asin(r / d)).
    const double delta = b.r / std::sqrt(d2 - b.r * b.r);
    if (beams.increment <= 0.0) {  // a single beam, along the centre
      if (std::abs(phi) <= delta + 1e-9) {
        ranges[0][0] = ranges[0][1] = 0;
        nranges = 1;
      }
    } else {
      const double inv_inc = 1.0 / beams.increment;
      const double first = phi + half_fov_;  // angle past beam 0
      // Beyond a full turn (a field of view near 360 deg) the span can wrap around.
      const bool wraps = half_fov_ + delta > kPi;
      for (const double shift : {0.0, -kTwoPi, kTwoPi}) {
        if (shift != 0.0 && !wraps) break;
        int k0 = static_cast<int>(std::ceil((first + shift - delta) * inv_inc - 1.0));
        int k1 = static_cast<int>(std::floor((first + shift + delta) * inv_inc + 1.0));
        k0 = std::max(k0, 0);
        k1 = std::min(k1, n - 1);
        if (k0 <= k1) {
          ranges[nranges][0] = k0;
          ranges[nranges][1] = k1;
          ++nranges;
        }
      }
    }
  }
  const double ox = o.x() - b.x, oy = o.y() - b.y;
  double* depth = depth_.data();
  for (int r = 0; r < nranges; ++r) {
    const int k0 = ranges[r][0], k1 = ranges[r][1];
    if (b.aligned) {
      const double x0 = -b.hx - ox, x1 = b.hx - ox, y0 = -b.hy - oy, y1 = b.hy - oy;
      for (int k = k0; k <= k1; ++k) {
        if (depth[k] <= near) continue;
        const double ix = inv_x_[k], iy = inv_y_[k];
        const double tx0 = x0 * ix, tx1 = x1 * ix, ty0 = y0 * iy, ty1 = y1 * iy;
        const double tmin = std::max(std::min(tx0, tx1), std::min(ty0, ty1));
        const double tmax = std::min(std::max(tx0, tx1), std::max(ty0, ty1));
        if (tmin > tmax || tmax < 0.0) continue;
        const double t = tmin >= 0.0 ? tmin : tmax;
        if (t < depth[k]) depth[k] = t;
      }
    } else {
      const double lox = b.c * ox + b.s * oy, loy = -b.s * ox + b.c * oy;
      const double x0 = -b.hx - lox, x1 = b.hx - lox, y0 = -b.hy - loy, y1 = b.hy - loy;
      for (int k = k0; k <= k1; ++k) {
        if (depth[k] <= near) continue;
        const double dx = b.c * dir_x_[k] + b.s * dir_y_[k], dy = -b.s * dir_x_[k] + b.c * dir_y_[k];
        const double ix = safe_inverse(dx), iy = safe_inverse(dy);
        const double tx0 = x0 * ix, tx1 = x1 * ix, ty0 = y0 * iy, ty1 = y1 * iy;
        const double tmin = std::max(std::min(tx0, tx1), std::min(ty0, ty1));
        const double tmax = std::min(std::max(tx0, tx1), std::max(ty0, ty1));
        if (tmin > tmax || tmax < 0.0) continue;
        const double t = tmin >= 0.0 ? tmin : tmax;
        if (t < depth[k]) depth[k] = t;
      }
    }
  }
}

double GridRays::max_depth(int n) const {
  double m0 = 0.0, m1 = 0.0, m2 = 0.0, m3 = 0.0;
  int k = 0;
  for (; k + 4 <= n; k += 4) {
    m0 = std::max(m0, depth_[k]);
    m1 = std::max(m1, depth_[k + 1]);
    m2 = std::max(m2, depth_[k + 2]);
    m3 = std::max(m3, depth_[k + 3]);
  }
  for (; k < n; ++k) m0 = std::max(m0, depth_[k]);
  return std::max(std::max(m0, m1), std::max(m2, m3));
}

void GridRays::scan(const Pose2D& sensor, const BeamPattern& beams, int self, float* out) {
  prepare_pattern(beams);
  const int n = beams.count;
  if (n <= 0) return;
  const double c = std::cos(sensor.theta), s = std::sin(sensor.theta);
  const double none = beams.range * (1.0 + 1e-12) + 1e-12;  // "no hit yet": just beyond range
  // A field of view of at most 180 deg lies in the half-plane ahead of its centre beam.
  const double fov = beams.increment * (n - 1);
  half_plane_ = fov <= kPi;
  half_fov_ = fov / 2;
  view_angle_ = sensor.theta + beams.angle_min + half_fov_;
  view_x_ = std::cos(view_angle_);
  view_y_ = std::sin(view_angle_);
  const double cell_reach = cell_ * std::sqrt(0.5);
  for (int k = 0; k < n; ++k) {
    const double dx = c * rel_c_[k] - s * rel_s_[k], dy = s * rel_c_[k] + c * rel_s_[k];
    dir_x_[k] = dx;
    dir_y_[k] = dy;
    inv_x_[k] = safe_inverse(dx);
    inv_y_[k] = safe_inverse(dy);
    depth_[k] = none;
  }
  const Vec2 o = sensor.position();
  robot_grid_.near(o, beams.range + robot_half_ * std::sqrt(2.0), [&](std::size_t j) {
    if (static_cast<int>(j) != self) project(robots_[j], o, beams);
  });
  if (++current_stamp_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    current_stamp_ = 1;
  }
  const int ix = static_cast<int>(std::floor((o.x() - gx0_) / cell_));
  const int iy = static_cast<int>(std::floor((o.y() - gy0_) / cell_));
  double bound = none;      // an upper bound of the farthest beam's current depth
  double next_refresh = cell_;
  for (const Offset& off : spiral_) {
    if (off.lower_bound > next_refresh) {
      bound = max_depth(n);
      next_refresh = off.lower_bound + cell_;
    }
    if (off.lower_bound > bound) break;  // every beam already hit something nearer
    const int cx = ix + off.dx, cy = iy + off.dy;
    if (cx < 0 || cy < 0 || cx >= nx_ || cy >= ny_) continue;
    if (half_plane_) {
      const double mx = gx0_ + (cx + 0.5) * cell_ - o.x(), my = gy0_ + (cy + 0.5) * cell_ - o.y();
      if (mx * view_x_ + my * view_y_ < -cell_reach) continue;  // the whole cell is behind the field of view
    }
    const std::size_t cidx = static_cast<std::size_t>(cy) * nx_ + cx;
    for (std::uint32_t k = cell_start_[cidx]; k < cell_start_[cidx + 1]; ++k) {
      const std::uint32_t bi = cell_items_[k];
      if (stamp_[bi] == current_stamp_) continue;
      stamp_[bi] = current_stamp_;
      project(boxes_[bi], o, beams);
    }
  }
  for (int k = 0; k < n; ++k)
    out[k] = depth_[k] <= beams.range ? static_cast<float>(depth_[k]) : std::numeric_limits<float>::infinity();
}

bool GridRays::segment_hits(const SBox& b, const Vec2& a, const Vec2& d) const {
  double ox = a.x() - b.x, oy = a.y() - b.y, dx = d.x(), dy = d.y();
  if (!b.aligned) {
    const double lx = b.c * ox + b.s * oy, ly = -b.s * ox + b.c * oy;
    const double ldx = b.c * dx + b.s * dy, ldy = -b.s * dx + b.c * dy;
    ox = lx;
    oy = ly;
    dx = ldx;
    dy = ldy;
  }
  double t0 = 0.0, t1 = 1.0;
  const double o[2] = {ox, oy}, dd[2] = {dx, dy}, h[2] = {b.hx, b.hy};
  for (int k = 0; k < 2; ++k) {
    if (dd[k] == 0.0) {
      if (std::abs(o[k]) > h[k]) return false;
      continue;
    }
    const double inv = 1.0 / dd[k];
    double ta = (-h[k] - o[k]) * inv, tb = (h[k] - o[k]) * inv;
    if (ta > tb) std::swap(ta, tb);
    t0 = std::max(t0, ta);
    t1 = std::min(t1, tb);
    if (t0 > t1) return false;
  }
  return true;
}

bool GridRays::line_of_sight(const Vec2& a, const Vec2& b) {
  const Vec2 d = b - a;
  if (++current_stamp_ == 0) {
    std::fill(stamp_.begin(), stamp_.end(), 0);
    current_stamp_ = 1;
  }
  const double fx = (a.x() - gx0_) / cell_, fy = (a.y() - gy0_) / cell_;
  const double ex = (b.x() - gx0_) / cell_, ey = (b.y() - gy0_) / cell_;
  int ix = static_cast<int>(std::floor(fx)), iy = static_cast<int>(std::floor(fy));
  const int jx = static_cast<int>(std::floor(ex)), jy = static_cast<int>(std::floor(ey));
  const double dcx = ex - fx, dcy = ey - fy;
  const int sx = dcx > 0 ? 1 : (dcx < 0 ? -1 : 0), sy = dcy > 0 ? 1 : (dcy < 0 ? -1 : 0);
  double tmx = sx != 0 ? ((ix + (sx > 0 ? 1 : 0)) - fx) / dcx : kInf;
  double tmy = sy != 0 ? ((iy + (sy > 0 ? 1 : 0)) - fy) / dcy : kInf;
  const double tdx = sx != 0 ? 1.0 / std::abs(dcx) : kInf, tdy = sy != 0 ? 1.0 / std::abs(dcy) : kInf;
  for (int guard = nx_ + ny_ + 4; guard > 0; --guard) {
    if (ix >= 0 && iy >= 0 && ix < nx_ && iy < ny_) {
      const std::size_t cidx = static_cast<std::size_t>(iy) * nx_ + ix;
      for (std::uint32_t k = cell_start_[cidx]; k < cell_start_[cidx + 1]; ++k) {
        const std::uint32_t bi = cell_items_[k];
        if (stamp_[bi] == current_stamp_) continue;
        stamp_[bi] = current_stamp_;
        if (segment_hits(boxes_[bi], a, d)) return false;
      }
    }
    if (ix == jx && iy == jy) break;
    if (tmx < tmy) {
      if (tmx > 1.0) break;
      ix += sx;
      tmx += tdx;
    } else {
      if (tmy > 1.0) break;
      iy += sy;
      tmy += tdy;
    }
  }
  return true;
}

}  // namespace usar::sim
