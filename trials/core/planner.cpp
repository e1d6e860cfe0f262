#include "trials/core/planner.h"

#include <algorithm>
#include <cmath>
#include <functional>
#include <limits>
#include <queue>

namespace usar::trials {

OperatorGrid::OperatorGrid(double w, double h, double cell)
    : area_(w, h, cell), blocked_(static_cast<std::size_t>(area_.width()) * area_.height(), 0) {}

std::size_t OperatorGrid::explored_cells() const { return area_.searched_cells(); }

double OperatorGrid::obstacle_fraction_explored() const {
  const std::size_t seen = area_.searched_cells();
  return seen == 0 ? 0.0 : static_cast<double>(area_.searched_obstacle_cells()) / static_cast<double>(seen);
}

bool OperatorGrid::near_obstacle(const Vec2& p, double clearance) const {
  const int k = static_cast<int>(std::ceil(clearance / cell())) + 1;
  const auto [cx, cy] = cell_of(p);
  for (int y = cy - k; y <= cy + k; ++y)
    for (int x = cx - k; x <= cx + k; ++x) {
      if (!inside(x, y) || !obstacle(x, y)) continue;
      // Distance from p to the obstacle cell's square.
      const double lx = x * cell(), ly = y * cell();
      const double dx = std::max({lx - p.x(), 0.0, p.x() - (lx + cell())});
      const double dy = std::max({ly - p.y(), 0.0, p.y() - (ly + cell())});
      if (std::hypot(dx, dy) <= clearance) return true;
    }
  return false;
}

double OperatorGrid::explored_fraction() const {
  return static_cast<double>(explored_cells()) / static_cast<double>(blocked_.size());
}

void OperatorGrid::inflate(double r) {
  std::fill(blocked_.begin(), blocked_.end(), 0);
  inflation_ = r;
  const int k = static_cast<int>(std::ceil(r / cell()));
  for (int y = 0; y < static_cast<int>(height()); ++y)
    for (int x = 0; x < static_cast<int>(width()); ++x) {
      const Vec2 c = centre(x, y);
      if (c.x() < r || c.y() < r || c.x() > area_.width_m() - r || c.y() > area_.height_m() - r) blocked_[index(x, y)] = 1;
      if (!obstacle(x, y)) continue;
      for (int dy = -k; dy <= k; ++dy)
        for (int dx = -k; dx <= k; ++dx)
          if (inside(x + dx, y + dy) && std::hypot(dx, dy) * cell() <= r) blocked_[index(x + dx, y + dy)] = 1;
    }
}

std::int32_t OperatorGrid::search(const Vec2& from, const std::function<bool(int, int)>& goal, std::size_t max_cells,
                                  bool known_only, std::vector<double>& dist, std::vector<std::int32_t>& prev) const {
  const auto [sx, sy] = cell_of(from);
  const std::size_t n = static_cast<std::size_t>(width()) * height();
  dist.assign(n, std::numeric_limits<double>::infinity());
  prev.assign(n, -1);
  using Item = std::pair<double, std::uint32_t>;
  std::priority_queue<Item, std::vector<Item>, std::greater<Item>> open;
  const std::uint32_t start = static_cast<std::uint32_t>(index(sx, sy));
  dist[start] = 0;
  open.push({0.0, start});
  std::size_t expanded = 0;
  static const int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const double escape = inflation_ / cell() + 1.0;  // in cells
  auto passable = [&](int x, int y) {
    if (!blocked(x, y)) return true;
    return !obstacle(x, y) && std::hypot(x - sx, y - sy) <= escape;
  };
  while (!open.empty() && expanded < max_cells) {
    const auto [d, i] = open.top();
    open.pop();
    if (d > dist[i]) continue;
    ++expanded;
    const int x = static_cast<int>(i % width()), y = static_cast<int>(i / width());
    if (i != start && goal(x, y)) return static_cast<std::int32_t>(i);
    // Unseen space can end a route but not carry it (the start always does).
    if (known_only && i != start && !explored(x, y)) continue;
    for (int k = 0; k < 8; ++k) {
      const int x2 = x + kDx[k], y2 = y + kDy[k];
      if (!inside(x2, y2) || !passable(x2, y2)) continue;
      // No corner cutting between two blocked cells.
      if (k >= 4 && (!passable(x + kDx[k], y) || !passable(x, y + kDy[k]))) continue;
      const std::uint32_t j = static_cast<std::uint32_t>(index(x2, y2));
      const double nd = d + (k < 4 ? 1.0 : 1.41421356237);
      if (nd < dist[j]) {
        dist[j] = nd;
        prev[j] = static_cast<std::int32_t>(i);
        open.push({nd, j});
      }
    }
  }
  return -1;
}

std::vector<Vec2> OperatorGrid::trace(std::int32_t end, const std::vector<std::int32_t>& prev) const {
  std::vector<Vec2> path;
  for (std::int32_t c = end; c != -1; c = prev[static_cast<std::size_t>(c)])
    path.push_back(centre(c % static_cast<int>(width()), c / static_cast<int>(width())));
  std::reverse(path.begin(), path.end());
  return path;
}

std::vector<Vec2> OperatorGrid::path_to(const Vec2& from, const std::function<bool(int, int)>& goal,
                                        std::size_t max_cells, bool known_only) const {
  std::vector<double> dist;
  std::vector<std::int32_t> prev;
  const std::int32_t end = search(from, goal, max_cells, known_only, dist, prev);
  return end < 0 ? std::vector<Vec2>{} : trace(end, prev);
}

std::vector<FrontierRegion> OperatorGrid::frontier_regions(const Vec2& from, double min_distance,
                                                           double view_range) const {
  std::vector<double> dist;
  std::vector<std::int32_t> prev;
  search(from, [](int, int) { return false; }, std::numeric_limits<std::size_t>::max(), true, dist, prev);
  const std::size_t n = dist.size();
  // Frontier cells: unsearched, not obstacles, reached by a route through seen-free space (so
  // next to a searched cell), at least min_distance away.
  std::vector<std::uint8_t> frontier(n, 0);
  for (std::size_t i = 0; i < n; ++i) {
    const int x = static_cast<int>(i % width()), y = static_cast<int>(i / width());
    if (std::isfinite(dist[i]) && !explored(x, y) && !obstacle(x, y) && (centre(x, y) - from).norm() >= min_distance)
      frontier[i] = 1;
  }
  static const int kDx[8] = {1, -1, 0, 0, 1, 1, -1, -1}, kDy[8] = {0, 0, 1, -1, 1, -1, 1, -1};
  const int reach = static_cast<int>(std::floor(view_range / cell()));
  const double swath = 2.0 * view_range;  // what a camera sweeps across while driving (m), see header
  std::vector<std::int32_t> region_of(n, -1);
  std::vector<std::int32_t> counted(n, -1);  // the region whose unsearched area already counts a cell
  std::vector<FrontierRegion> out;
  for (std::size_t seed = 0; seed < n; ++seed) {
    if (frontier[seed] == 0 || region_of[seed] != -1) continue;
    const auto id = static_cast<std::int32_t>(out.size());
    FrontierRegion r;
    std::int32_t nearest = static_cast<std::int32_t>(seed);
    std::vector<std::uint32_t> cells{static_cast<std::uint32_t>(seed)};
    region_of[seed] = id;
    for (std::size_t k = 0; k < cells.size(); ++k) {  // 8-connected component of frontier cells
      const std::uint32_t i = cells[k];
      if (dist[i] < dist[static_cast<std::size_t>(nearest)]) nearest = static_cast<std::int32_t>(i);
      const int x = static_cast<int>(i % width()), y = static_cast<int>(i / width());
      for (int d = 0; d < 8; ++d) {
        const int x2 = x + kDx[d], y2 = y + kDy[d];
        if (!inside(x2, y2)) continue;
        const std::size_t j = index(x2, y2);
        if (frontier[j] == 0 || region_of[j] != -1) continue;
        region_of[j] = id;
        cells.push_back(static_cast<std::uint32_t>(j));
      }
    }
    // Its unsearched area: unsearched, non-obstacle cells connected to it through unsearched
    // space, within view_range of the frontier cell the flood came from.
    std::vector<std::pair<std::uint32_t, std::uint32_t>> flood;  // (cell, frontier cell it came from)
    for (std::uint32_t c : cells) {
      counted[c] = id;
      flood.push_back({c, c});
    }
    for (std::size_t k = 0; k < flood.size(); ++k) {
      const auto [i, src] = flood[k];
      const int x = static_cast<int>(i % width()), y = static_cast<int>(i / width());
      const int ox = static_cast<int>(src % width()), oy = static_cast<int>(src / width());
      for (int d = 0; d < 4; ++d) {
        const int x2 = x + kDx[d], y2 = y + kDy[d];
        if (!inside(x2, y2) || explored(x2, y2) || obstacle(x2, y2)) continue;
        if ((x2 - ox) * (x2 - ox) + (y2 - oy) * (y2 - oy) > reach * reach) continue;
        const std::size_t j = index(x2, y2);
        if (counted[j] == id) continue;
        counted[j] = id;
        flood.push_back({static_cast<std::uint32_t>(j), src});
      }
    }
    r.frontier_cells = cells.size();
    r.unsearched_m2 = static_cast<double>(flood.size()) * cell() * cell();
    r.path = trace(nearest, prev);
    r.route_m = dist[static_cast<std::size_t>(nearest)] * cell();
    r.worth = r.unsearched_m2 / (r.route_m + r.unsearched_m2 / swath);
    r.cells = std::move(cells);
    out.push_back(std::move(r));
  }
  return out;
}

std::vector<Vec2> OperatorGrid::path_to_best_region(const Vec2& from, double min_distance, double view_range,
                                                    const std::vector<Vec2>& claimed) const {
  const auto regions = frontier_regions(from, min_distance, view_range);
  const FrontierRegion* best = nullptr;
  const FrontierRegion* best_free = nullptr;
  auto is_claimed = [&](const FrontierRegion& r) {
    for (const Vec2& c : claimed)
      for (std::uint32_t i : r.cells)
        if ((centre(static_cast<int>(i % width()), static_cast<int>(i / width())) - c).norm() <= view_range) return true;
    return false;
  };
  for (const auto& r : regions) {
    if (best == nullptr || r.worth > best->worth) best = &r;
    if ((best_free == nullptr || r.worth > best_free->worth) && !is_claimed(r)) best_free = &r;
  }
  if (best_free != nullptr) return best_free->path;
  return best == nullptr ? std::vector<Vec2>{} : best->path;
}

std::vector<Vec2> OperatorGrid::path_to_frontier(const Vec2& from, double min_distance) const {
  return path_to(
      from,
      [this, from, min_distance](int x, int y) {
        if (explored(x, y) || (centre(x, y) - from).norm() < min_distance) return false;
        for (int dy = -1; dy <= 1; ++dy)
          for (int dx = -1; dx <= 1; ++dx)
            if (inside(x + dx, y + dy) && explored(x + dx, y + dy)) return true;
        return false;
      },
      200000, true);
}

bool OperatorGrid::unsearched_within(const Vec2& from, double route_m) const {
  std::vector<double> dist;
  std::vector<std::int32_t> prev;
  const std::int32_t end = search(
      from, [this](int x, int y) { return !explored(x, y); }, 200000, true, dist, prev);
  return end >= 0 && dist[static_cast<std::size_t>(end)] * cell() <= route_m;
}

std::vector<Vec2> OperatorGrid::path_away(const Vec2& from, double distance) const {
  return path_to(
      from, [this, from, distance](int x, int y) { return explored(x, y) && (centre(x, y) - from).norm() >= distance; },
      200000, true);
}

std::vector<Vec2> OperatorGrid::route_clicks(const std::vector<Vec2>& path, double max_leg) const {
  std::vector<Vec2> out;
  if (path.empty()) return out;
  const auto [sx, sy] = cell_of(path.front());
  const double escape = inflation_ / cell() + 1.0;
  auto passable = [&](int x, int y) {
    if (obstacle(x, y)) return false;
    if (std::hypot(x - sx, y - sy) <= escape) return true;  // the start zone, as in path_to()
    return !blocked(x, y) && explored(x, y);
  };
  auto clear = [&](const Vec2& a, const Vec2& b) {
    const double d = (b - a).norm();
    const int steps = std::max(1, static_cast<int>(std::ceil(d / (0.25 * cell()))));
    for (int k = 0; k <= steps; ++k) {
      const auto [x, y] = cell_of(a + (b - a) * (static_cast<double>(k) / steps));
      if (!passable(x, y)) return false;
    }
    return true;
  };
  std::size_t at = 0;
  Vec2 from = path.front();
  while (at + 1 < path.size()) {
    std::size_t next = at + 1;
    for (std::size_t j = at + 1; j < path.size(); ++j) {
      if ((path[j] - from).norm() > max_leg) break;
      // The path's last cell may be unexplored (a frontier): reaching it is the point.
      if (clear(from, path[j]) || (j + 1 == path.size() && clear(from, path[j - 1]))) next = j;
    }
    out.push_back(path[next]);
    from = path[next];
    at = next;
  }
  return out;
}

}  // namespace usar::trials
