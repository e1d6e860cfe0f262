#include "sim_service/core/generator.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "common/core/params.h"
#include "common/core/rng.h"

namespace usar::sim {
namespace {

constexpr int kVoidAttempts = 300;  // candidate placements per void before void generation stops

std::string pct(double fraction) { return format_number(std::round(fraction * 1000.0) / 10.0) + " %"; }

/// An incremental uniform grid of points for "anything within r?" queries.
class SpatialHash {
 public:
  SpatialHash(double width, double height, double cell)
      : cell_(cell),
        nx_(std::max(1, static_cast<int>(std::ceil(width / cell)))),
        ny_(std::max(1, static_cast<int>(std::ceil(height / cell)))),
        cells_(static_cast<std::size_t>(nx_) * ny_) {}

  void insert(const Vec2& p) {
    points_.push_back(p);
    cells_[index(ix(p.x()), iy(p.y()))].push_back(static_cast<std::uint32_t>(points_.size() - 1));
  }
  /// True if some point lies strictly closer than r to p.
  bool any_within(const Vec2& p, double r) const {
    const int x0 = ix(p.x() - r), x1 = ix(p.x() + r), y0 = iy(p.y() - r), y1 = iy(p.y() + r);
    const double r2 = r * r;
    for (int y = y0; y <= y1; ++y)
      for (int x = x0; x <= x1; ++x)
        for (std::uint32_t k : cells_[index(x, y)])
          if ((points_[k] - p).squaredNorm() < r2) return true;
    return false;
  }

 private:
  int ix(double x) const { return std::clamp(static_cast<int>(std::floor(x / cell_)), 0, nx_ - 1); }
  int iy(double y) const { return std::clamp(static_cast<int>(std::floor(y / cell_)), 0, ny_ - 1); }
  std::size_t index(int x, int y) const { return static_cast<std::size_t>(y) * nx_ + x; }
  double cell_;
  int nx_, ny_;
  std::vector<std::vector<std::uint32_t>> cells_;
  std::vector<Vec2> points_;
};

int draw_int(Rng& rng, int lo, int hi) { return lo + static_cast<int>(rng.below(static_cast<std::uint64_t>(hi - lo + 1))); }

/// One side of a void's wall: `slots` non-corner wall positions.
struct Side {
  int slots = 0;
  std::vector<std::pair<int, int>> openings;  // [first, last] slot
};

/// Places `count` openings on the four sides (bottom, top, left, right); false if they do not fit.
bool place_openings(Rng& rng, int count, int max_width, Side sides[4]) {
  for (int k = 0; k < count; ++k) {
    bool placed = false;
    for (int attempt = 0; attempt < 40 && !placed; ++attempt) {
      Side& side = sides[rng.below(4)];
      const int width = std::min(draw_int(rng, 1, max_width), side.slots);
      const int first = draw_int(rng, 0, side.slots - width);
      const int last = first + width - 1;
      bool clash = false;
      // Openings on one side keep at least one wall obstacle between them.
      for (const auto& o : side.openings)
        if (first <= o.second + 1 && o.first <= last + 1) clash = true;
      if (clash) continue;
      side.openings.emplace_back(first, last);
      placed = true;
    }
    if (!placed) return false;
  }
  return true;
}

bool in_opening(const Side& side, int slot) {
  for (const auto& o : side.openings)
    if (slot >= o.first && slot <= o.second) return true;
  return false;
}

}  // namespace

Aabb void_footprint(const Void& v, double s) { return {v.x - s, v.y - s, v.x + v.width + s, v.y + v.height + s}; }

std::vector<int> wall_membership(const World& w) {
  std::vector<int> out(w.obstacles.size(), -1);
  for (std::size_t i = 0; i < w.obstacles.size(); ++i) {
    const Box& o = w.obstacles[i];
    const Vec2 c(o.x, o.y);
    for (std::size_t v = 0; v < w.voids.size(); ++v) {
      const Void& vd = w.voids[v];
      const Aabb outer = void_footprint(vd, o.width);
      const Aabb inner{vd.x, vd.y, vd.x + vd.width, vd.y + vd.height};
      const double eps = 1e-6;
      const bool in_outer = c.x() > outer.x0 - eps && c.x() < outer.x1 + eps && c.y() > outer.y0 - eps && c.y() < outer.y1 + eps;
      const bool in_inner = c.x() > inner.x0 + eps && c.x() < inner.x1 - eps && c.y() > inner.y0 + eps && c.y() < inner.y1 - eps;
      if (in_outer && !in_inner) {
        out[i] = static_cast<int>(v);
        break;
      }
    }
  }
  return out;
}

void validate(const GeneratorConfig& c) {
  auto fail = [](const std::string& what) { throw GenerationError("invalid generator inputs: " + what); };
  if (c.width_m <= 0 || c.height_m <= 0) fail("the arena needs a positive size");
  if (c.obstacle_size_m <= 0) fail("obstacle_size_m must be positive");
  if (c.obstacle_coverage < 0 || c.obstacle_coverage >= 1) fail("obstacle_coverage must be in [0, 1)");
  if (c.max_voids < 0) fail("max_voids must not be negative");
  if (c.void_min_m > c.void_max_m) fail("void_min_m (" + format_number(c.void_min_m) + ") exceeds void_max_m");
  const int kmin = static_cast<int>(std::ceil(c.void_min_m / c.obstacle_size_m - 1e-9));
  const int kmax = static_cast<int>(std::floor(c.void_max_m / c.obstacle_size_m + 1e-9));
  if (c.max_voids > 0 && (kmin > kmax || kmin < 1))
    fail("no whole number of " + format_number(c.obstacle_size_m) + " m obstacles lies between void_min_m " +
         format_number(c.void_min_m) + " and void_max_m " + format_number(c.void_max_m));
  if (c.void_min_openings < 1 || c.void_min_openings > c.void_max_openings)
    fail("void openings must satisfy 1 <= void_min_openings <= void_max_openings");
  if (c.void_opening_max_obstacles < 1) fail("void_opening_max_obstacles must be at least 1");
  if (c.real_victims < 0 || c.negative_victims < 0 || c.robots < 0) fail("counts must not be negative");
}

World generate_world(const GeneratorConfig& cfg) {
  validate(cfg);
  World w;
  w.seed = cfg.seed;
  w.width = cfg.width_m;
  w.height = cfg.height_m;
  w.name = "generated_s" + std::to_string(cfg.seed) + "_c" +
           std::to_string(static_cast<int>(std::lround(cfg.obstacle_coverage * 100)));
  Rng rng(cfg.seed);
  const double s = cfg.obstacle_size_m;
  const double area = w.width * w.height;
  const double target = cfg.obstacle_coverage * area;
  const double per_obstacle = s * s;
  const std::string where = "world seed " + std::to_string(cfg.seed) + ", target coverage " + pct(cfg.obstacle_coverage);
  SpatialHash obstacle_hash(w.width, w.height, std::max(s, 1.0));
  double covered = 0.0;
  auto add_obstacle = [&](double x, double y) {
    w.obstacles.push_back({x, y, s, s, 0.0});
    obstacle_hash.insert({x, y});
    covered += per_obstacle;
  };

  // 1. Voids, to the degree the coverage budget allows.
  const int kmin = static_cast<int>(std::ceil(cfg.void_min_m / s - 1e-9));
  const int kmax = static_cast<int>(std::floor(cfg.void_max_m / s + 1e-9));
  std::vector<Aabb> footprints;
  const int smallest_void = 2 * (kmin + 2) + 2 * kmin - cfg.void_max_openings * cfg.void_opening_max_obstacles;
  for (int attempts = 0; static_cast<int>(w.voids.size()) < cfg.max_voids && attempts < kVoidAttempts; ++attempts) {
    if (covered + std::max(smallest_void, 1) * per_obstacle > target + 1e-9) break;  // no void fits the budget
    const int kw = draw_int(rng, kmin, kmax), kh = draw_int(rng, kmin, kmax);
    const double iw = kw * s, ih = kh * s;
    if (iw + 2 * s > w.width || ih + 2 * s > w.height) continue;
    Void v;
    v.x = rng.uniform(s, w.width - iw - s);
    v.y = rng.uniform(s, w.height - ih - s);
    v.width = iw;
    v.height = ih;
    const Aabb fp = void_footprint(v, s);
    bool overlap = false;
    for (const Aabb& other : footprints) overlap = overlap || fp.overlaps(other);
    if (overlap) continue;
    Side sides[4];  // bottom, top, left, right
    sides[0].slots = sides[1].slots = kw;
    sides[2].slots = sides[3].slots = kh;
    const int openings = draw_int(rng, cfg.void_min_openings, cfg.void_max_openings);
    if (!place_openings(rng, openings, cfg.void_opening_max_obstacles, sides)) continue;
    int removed = 0;
    for (const Side& side : sides)
      for (const auto& o : side.openings) removed += o.second - o.first + 1;
    const int wall = 2 * (kw + 2) + 2 * kh - removed;
    if (covered + wall * per_obstacle > target + 1e-9) continue;  // too big for what is left: try another
    // Walls: the bottom and top rows include the corners; slots are the non-corner positions.
    const double yb = v.y - s / 2, yt = v.y + ih + s / 2, xl = v.x - s / 2, xr = v.x + iw + s / 2;
    add_obstacle(xl, yb);
    add_obstacle(xr, yb);
    add_obstacle(xl, yt);
    add_obstacle(xr, yt);
    for (int j = 0; j < kw; ++j) {
      const double x = v.x + (j + 0.5) * s;
      if (!in_opening(sides[0], j)) add_obstacle(x, yb);
      if (!in_opening(sides[1], j)) add_obstacle(x, yt);
    }
    for (int j = 0; j < kh; ++j) {
      const double y = v.y + (j + 0.5) * s;
      if (!in_opening(sides[2], j)) add_obstacle(xl, y);
      if (!in_opening(sides[3], j)) add_obstacle(xr, y);
    }
    for (const auto& o : sides[0].openings) v.openings.push_back({{v.x + o.first * s, yb}, {v.x + (o.second + 1) * s, yb}});
    for (const auto& o : sides[1].openings) v.openings.push_back({{v.x + o.first * s, yt}, {v.x + (o.second + 1) * s, yt}});
    for (const auto& o : sides[2].openings) v.openings.push_back({{xl, v.y + o.first * s}, {xl, v.y + (o.second + 1) * s}});
    for (const auto& o : sides[3].openings) v.openings.push_back({{xr, v.y + o.first * s}, {xr, v.y + (o.second + 1) * s}});
    footprints.push_back(fp);
    w.voids.push_back(std::move(v));
    attempts = 0;
  }

  // 2. Single obstacles until the coverage meets the target.
  const long needed = std::max(0L, std::lround((target - covered) / per_obstacle));
  const long max_attempts = 20000 + 2000 * needed;
  long placed = 0, attempts = 0;
  while (placed < needed) {
    if (++attempts > max_attempts)
      throw GenerationError(where + ": placed only " + std::to_string(placed) + " of " + std::to_string(needed) +
                            " single obstacles in " + std::to_string(max_attempts) + " attempts (coverage " +
                            pct(covered / area) + "): the spacing rules (obstacle-obstacle " +
                            format_number(cfg.spacing_obstacle_obstacle_m) + " m, obstacle-void " +
                            format_number(cfg.spacing_obstacle_void_m) + " m from " + std::to_string(w.voids.size()) +
                            " voids) leave too little room; lower the coverage or max_voids");
    const Vec2 p(rng.uniform(s / 2, w.width - s / 2), rng.uniform(s / 2, w.height - s / 2));
    bool ok = true;
    for (const Aabb& fp : footprints)
      if (fp.distance(p) < cfg.spacing_obstacle_void_m) {
        ok = false;
        break;
      }
    if (!ok || obstacle_hash.any_within(p, cfg.spacing_obstacle_obstacle_m)) continue;
    add_obstacle(p.x(), p.y());
    ++placed;
  }
  const double achieved = covered / area;
  if (std::abs(achieved - cfg.obstacle_coverage) > cfg.coverage_tolerance)
    throw GenerationError(where + ": coverage " + pct(achieved) + " misses the target by more than " +
                          pct(cfg.coverage_tolerance) + " (one obstacle is " + pct(per_obstacle / area) +
                          " of this arena)");

  // 3. Victims.
  const int victims = cfg.real_victims + cfg.negative_victims;
  const double victim_margin = std::max(kVictimSize / 2, cfg.spacing_victim_obstacle_m - s / 2);
  SpatialHash victim_hash(w.width, w.height, std::max(cfg.spacing_victim_victim_m, 1.0));
  attempts = 0;
  const long victim_attempts = 20000 + 2000L * victims;
  while (static_cast<int>(w.victims.size()) < victims) {
    if (++attempts > victim_attempts)
      throw GenerationError(where + ": placed only " + std::to_string(w.victims.size()) + " of " +
                            std::to_string(victims) + " victims (victim-obstacle " +
                            format_number(cfg.spacing_victim_obstacle_m) + " m, victim-victim " +
                            format_number(cfg.spacing_victim_victim_m) + " m)");
    if (w.width <= 2 * victim_margin || w.height <= 2 * victim_margin) continue;
    const Vec2 p(rng.uniform(victim_margin, w.width - victim_margin), rng.uniform(victim_margin, w.height - victim_margin));
    if (obstacle_hash.any_within(p, cfg.spacing_victim_obstacle_m) || victim_hash.any_within(p, cfg.spacing_victim_victim_m))
      continue;
    const auto id = static_cast<std::uint32_t>(w.victims.size() + 1);
    w.victims.push_back({id, 100 + id, p, static_cast<int>(w.victims.size()) < cfg.real_victims});
    victim_hash.insert(p);
  }

  // 4. Robots.
  const double robot_margin = cfg.spacing_robot_obstacle_m;
  SpatialHash robot_hash(w.width, w.height, std::max(cfg.spacing_robot_robot_m, 1.0));
  attempts = 0;
  const long robot_attempts = 20000 + 5000L * cfg.robots;
  while (static_cast<int>(w.robots.size()) < cfg.robots) {
    if (++attempts > robot_attempts || w.width <= 2 * robot_margin || w.height <= 2 * robot_margin)
      throw GenerationError(where + ": placed only " + std::to_string(w.robots.size()) + " of " +
                            std::to_string(cfg.robots) + " robots (robot-obstacle and robot-wall " +
                            format_number(cfg.spacing_robot_obstacle_m) + " m, robot-robot " +
                            format_number(cfg.spacing_robot_robot_m) + " m)");
    const Vec2 p(rng.uniform(robot_margin, w.width - robot_margin), rng.uniform(robot_margin, w.height - robot_margin));
    if (obstacle_hash.any_within(p, cfg.spacing_robot_obstacle_m) || robot_hash.any_within(p, cfg.spacing_robot_robot_m))
      continue;
    const double heading = rng.uniform(-kPi, kPi);
    w.robots.push_back({"robot_" + std::to_string(w.robots.size() + 1), Pose2D{p.x(), p.y(), heading}});
    robot_hash.insert(p);
  }
  return w;
}

}  // namespace usar::sim
