#include "sim_service/core/difficulty.h"

#include <algorithm>
#include <cmath>
#include <limits>
#include <numeric>

#include "sim_service/core/box_geometry.h"
#include "sim_service/core/coverage.h"
#include "sim_service/core/generator.h"
#include "sim_service/core/point_grid.h"
#include "sim_service/core/ray_caster.h"

namespace usar::sim {
namespace {

constexpr double kInf = std::numeric_limits<double>::infinity();

struct UnionFind {
  explicit UnionFind(std::size_t n) : parent(n) { std::iota(parent.begin(), parent.end(), 0); }
  std::size_t find(std::size_t i) {
    while (parent[i] != i) i = parent[i] = parent[parent[i]];
    return i;
  }
  void join(std::size_t a, std::size_t b) { parent[find(a)] = find(b); }
  std::vector<std::size_t> parent;
};

/// The grid every cell-based measure shares.
struct Grid {
  int nx = 0, ny = 0;
  double cell = 0.1;
  std::size_t size() const { return static_cast<std::size_t>(nx) * ny; }
  Vec2 centre(std::size_t i) const {
    return {(static_cast<double>(i % nx) + 0.5) * cell, (static_cast<double>(i / nx) + 0.5) * cell};
  }
  std::size_t index(const Vec2& p) const {
    const int ix = std::clamp(static_cast<int>(p.x() / cell), 0, nx - 1);
    const int iy = std::clamp(static_cast<int>(p.y() / cell), 0, ny - 1);
    return static_cast<std::size_t>(iy) * nx + ix;
  }
};

int count_narrow_passages(const World& w, const DifficultyConfig& cfg, int* gaps_out) {
  // Structures: each void's wall, each single obstacle, each arena wall.
  std::vector<Box> boxes = w.obstacles;
  std::vector<int> structure = wall_membership(w);
  int next = static_cast<int>(w.voids.size());
  for (int& s : structure)
    if (s < 0) s = next++;
  for (const Box& wall : arena_walls(w)) {
    boxes.push_back(wall);
    structure.push_back(next++);
  }
  std::vector<Vec2> centres;
  double reach = 0.0;
  for (const Box& b : boxes) {
    centres.emplace_back(b.x, b.y);
    reach = std::max(reach, std::hypot(b.width, b.height) / 2);
  }
  PointGrid grid;
  grid.build(centres, std::max(2.0, 2 * reach + cfg.narrow_max_m));
  std::vector<Vec2> midpoints;
  for (std::size_t i = 0; i < boxes.size(); ++i) {
    const double search = std::hypot(boxes[i].width, boxes[i].height) / 2 + reach + cfg.narrow_max_m;
    grid.near(centres[i], search, [&](std::size_t j) {
      if (j <= i || structure[j] == structure[i]) return;
      Vec2 pa, pb;
      const double gap = box_distance(boxes[i], boxes[j], &pa, &pb);
      if (gap < cfg.narrow_min_m || gap >= cfg.narrow_max_m) return;
      // The gap must be open: no third box across its shortest segment (boxes that
      // only touch its ends, like the next obstacle of the same wall, do not count).
      const Vec2 along = (pb - pa) / gap;
      const Vec2 a = pa + along * 1e-3, b = pb - along * 1e-3;
      bool blocked = false;
      grid.near((pa + pb) / 2, gap / 2 + reach, [&](std::size_t k) {
        if (!blocked && k != i && k != j && segment_hits_box(a, b, boxes[k])) blocked = true;
      });
      if (!blocked) midpoints.push_back((pa + pb) / 2);
    });
  }
  *gaps_out = static_cast<int>(midpoints.size());
  UnionFind uf(midpoints.size());
  PointGrid mgrid;
  mgrid.build(midpoints, std::max(cfg.narrow_link_m, 0.1));
  for (std::size_t i = 0; i < midpoints.size(); ++i)
    mgrid.near(midpoints[i], cfg.narrow_link_m, [&](std::size_t j) {
      if ((midpoints[i] - midpoints[j]).norm() < cfg.narrow_link_m) uf.join(i, j);
    });
  int passages = 0;
  for (std::size_t i = 0; i < midpoints.size(); ++i) passages += uf.find(i) == i;
  return passages;
}

double clustering_index(const World& w, const DifficultyConfig& cfg) {
  const int qx = std::max(1, static_cast<int>(std::round(w.width / cfg.cluster_cell_m)));
  const int qy = std::max(1, static_cast<int>(std::round(w.height / cfg.cluster_cell_m)));
  const double sx = w.width / qx, sy = w.height / qy;
  std::vector<double> area(static_cast<std::size_t>(qx) * qy, 0.0);
  for (const Box& b : w.obstacles) {
    const Aabb a = box_aabb(b);
    const double scale = (b.width * b.height) / std::max(1e-12, (a.x1 - a.x0) * (a.y1 - a.y0));  // rotated boxes: spread evenly
    for (int iy = std::max(0, static_cast<int>(a.y0 / sy)); iy < qy && iy * sy < a.y1; ++iy)
      for (int ix = std::max(0, static_cast<int>(a.x0 / sx)); ix < qx && ix * sx < a.x1; ++ix) {
        const double ox = std::min(a.x1, (ix + 1) * sx) - std::max(a.x0, ix * sx);
        const double oy = std::min(a.y1, (iy + 1) * sy) - std::max(a.y0, iy * sy);
        if (ox > 0 && oy > 0) area[static_cast<std::size_t>(iy) * qx + ix] += ox * oy * scale;
      }
  }
  double mean = 0.0;
  for (double& a : area) mean += (a /= sx * sy);
  mean /= static_cast<double>(area.size());
  if (mean <= 0.0) return 0.0;
  double var = 0.0;
  for (double a : area) var += (a - mean) * (a - mean);
  var /= static_cast<double>(area.size());
  return std::sqrt(var) / mean;
}

}  // namespace

DifficultyReport evaluate_difficulty(const World& w, const DifficultyConfig& cfg) {
  DifficultyReport r;
  Grid g;
  g.cell = cfg.cell_m;
  g.nx = std::max(1, static_cast<int>(std::round(w.width / cfg.cell_m)));
  g.ny = std::max(1, static_cast<int>(std::round(w.height / cfg.cell_m)));
  const std::size_t n = g.size();

  // Clearance and the repulsive potential of every cell, from the boxes near it.
  const std::vector<Box> boxes = static_boxes(w);
  std::vector<Box> pieces;  // arena walls split so the grid query stays local
  for (const Box& b : boxes) {
    const bool along_x = b.width >= b.height;
    const double len = along_x ? b.width : b.height;
    const int k = std::max(1, static_cast<int>(std::ceil(len / 1.0)));
    for (int i = 0; i < k; ++i) {
      Box p = b;
      const double off = -len / 2 + (i + 0.5) * len / k;
      (along_x ? p.x : p.y) += off;
      (along_x ? p.width : p.height) = len / k;
      pieces.push_back(p);
    }
  }
  std::vector<Vec2> centres;
  double reach = 0.0;
  for (const Box& b : pieces) {
    centres.emplace_back(b.x, b.y);
    reach = std::max(reach, std::hypot(b.width, b.height) / 2);
  }
  PointGrid grid;
  grid.build(centres, std::max(1.0, cfg.influence_m));
  std::vector<double> clearance(n, kInf), potential(n, kInf);
  std::vector<std::uint8_t> free(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const Vec2 c = g.centre(i);
    double rep = 0.0, dmin = kInf;
    grid.near(c, cfg.influence_m + reach, [&](std::size_t k) {
      const double d = distance_to_box(c, pieces[k]);
      dmin = std::min(dmin, d);
      if (d < cfg.influence_m) {
        const double v = 1.0 / std::max(d, 1e-6) - 1.0 / cfg.influence_m;
        rep += v * v;
      }
    });
    clearance[i] = dmin;
    if (dmin < cfg.clearance_m) continue;
    free[i] = 1;
    double goal = kInf;
    for (const Victim& v : w.victims) goal = std::min(goal, (v.position - c).norm());
    if (w.victims.empty()) goal = 0.0;
    potential[i] = goal + cfg.repulsion_gain * rep;
  }

  // Reachability from the robots' starts (4-connected free cells).
  std::vector<std::uint8_t> reached(n, 0);
  std::vector<std::size_t> todo;
  for (const RobotStart& rs : w.robots) {
    const std::size_t s = g.index(rs.pose.position());
    if (free[s] && !reached[s]) {
      reached[s] = 1;
      todo.push_back(s);
    }
  }
  while (!todo.empty()) {
    const std::size_t c = todo.back();
    todo.pop_back();
    const int x = static_cast<int>(c % g.nx), y = static_cast<int>(c / g.nx);
    const int dx[4] = {1, -1, 0, 0}, dy[4] = {0, 0, 1, -1};
    for (int k = 0; k < 4; ++k) {
      const int ax = x + dx[k], ay = y + dy[k];
      if (ax < 0 || ay < 0 || ax >= g.nx || ay >= g.ny) continue;
      const std::size_t a = static_cast<std::size_t>(ay) * g.nx + ax;
      if (free[a] && !reached[a]) {
        reached[a] = 1;
        todo.push_back(a);
      }
    }
  }
  std::size_t free_cells = 0, reachable_cells = 0;
  for (std::size_t i = 0; i < n; ++i) {
    free_cells += free[i];
    reachable_cells += reached[i];
  }
  r.free_fraction = static_cast<double>(free_cells) / static_cast<double>(n);
  r.reachable_fraction = free_cells ? static_cast<double>(reachable_cells) / static_cast<double>(free_cells) : 0.0;

  // Heuristic 1: voids whose interior no robot reaches.
  for (const Void& v : w.voids) {
    bool entered = false;
    for (std::size_t i = 0; i < n && !entered; ++i) {
      if (!reached[i]) continue;
      const Vec2 c = g.centre(i);
      entered = c.x() > v.x && c.x() < v.x + v.width && c.y() > v.y && c.y() < v.y + v.height;
    }
    r.inaccessible_voids += entered ? 0 : 1;
  }

  // Steepest descent: each reachable cell drains to its lowest 8-neighbour when that is lower.
  std::vector<std::int64_t> next(n, -1);
  auto near_goal = [&](const Vec2& p) {
    for (const Victim& v : w.victims)
      if ((v.position - p).norm() <= cfg.goal_radius_m) return true;
    return false;
  };
  std::vector<std::size_t> traps;
  // Without goals nothing pulls a robot anywhere: no traps by definition.
  for (std::size_t i = 0; i < n && !w.victims.empty(); ++i) {
    if (!reached[i]) continue;
    const int x = static_cast<int>(i % g.nx), y = static_cast<int>(i / g.nx);
    double best = potential[i];
    for (int dy = -1; dy <= 1; ++dy)
      for (int dx = -1; dx <= 1; ++dx) {
        if (dx == 0 && dy == 0) continue;
        const int ax = x + dx, ay = y + dy;
        if (ax < 0 || ay < 0 || ax >= g.nx || ay >= g.ny) continue;
        const std::size_t a = static_cast<std::size_t>(ay) * g.nx + ax;
        if (reached[a] && potential[a] < best) {
          best = potential[a];
          next[i] = static_cast<std::int64_t>(a);
        }
      }
    if (next[i] < 0 && !near_goal(g.centre(i))) traps.push_back(i);
  }

  // Basins: trap cells within merge_m of each other are one local minimum.
  UnionFind uf(traps.size());
  std::vector<Vec2> trap_points;
  for (std::size_t t : traps) trap_points.push_back(g.centre(t));
  PointGrid trap_grid;
  trap_grid.build(trap_points, std::max(cfg.merge_m, cfg.cell_m));
  for (std::size_t a = 0; a < traps.size(); ++a)
    trap_grid.near(trap_points[a], cfg.merge_m, [&](std::size_t b) {
      if (b > a && (trap_points[a] - trap_points[b]).norm() < cfg.merge_m) uf.join(a, b);
    });
  std::vector<std::int64_t> lowest(traps.size(), -1);
  for (std::size_t a = 0; a < traps.size(); ++a) {
    const std::size_t root = uf.find(a);
    if (lowest[root] < 0 || potential[traps[a]] < potential[traps[static_cast<std::size_t>(lowest[root])]])
      lowest[root] = static_cast<std::int64_t>(a);
  }
  for (std::size_t a = 0; a < traps.size(); ++a)
    if (uf.find(a) == a) {
      ++r.local_minima;
      r.minima.push_back(g.centre(traps[static_cast<std::size_t>(lowest[a])]));
    }

  // Trapped area: follow the descent from every reachable cell (memoised, in order of potential).
  std::vector<std::size_t> order;
  for (std::size_t i = 0; i < n; ++i)
    if (reached[i]) order.push_back(i);
  std::sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) { return potential[a] < potential[b]; });
  std::vector<std::uint8_t> trapped(n, 0);
  std::vector<std::uint8_t> is_trap(n, 0);
  for (std::size_t t : traps) is_trap[t] = 1;
  std::size_t trapped_cells = 0;
  for (std::size_t i : order) {
    trapped[i] = next[i] < 0 ? is_trap[i] : trapped[static_cast<std::size_t>(next[i])];
    trapped_cells += trapped[i];
  }
  r.trapped_fraction = reachable_cells ? static_cast<double>(trapped_cells) / static_cast<double>(reachable_cells) : 0.0;

  r.narrow_passages = count_narrow_passages(w, cfg, &r.narrow_gaps);
  r.clustering = clustering_index(w, cfg);
  return r;
}

}  // namespace usar::sim
