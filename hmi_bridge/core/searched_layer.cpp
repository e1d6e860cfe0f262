#include "hmi_bridge/core/searched_layer.h"

namespace usar::bridge {

void SearchedLayer::set_arena(double width_m, double height_m) {
  if (area_ && area_->width_m() == width_m && area_->height_m() == height_m) return;
  area_.emplace(width_m, height_m, config_.cell_m);
}

void SearchedLayer::look(const MergedMap& map, Tick now, const std::vector<Pose2D>& poses) {
  if (!area_) return;
  std::vector<Vec2> obstacles;
  if (map.geometry()) obstacles = shown_cell_centres(map.display(now, config_.cell_m));
  area_->look(obstacles, poses, searched_half_fov(config_.camera_fov_deg), config_.range_m);
}

std::optional<GridGeometry> SearchedLayer::geometry() const {
  if (!area_) return std::nullopt;
  GridGeometry g;
  g.resolution = area_->cell();
  g.width = static_cast<int>(area_->width());
  g.height = static_cast<int>(area_->height());
  g.origin_x = 0.0;
  g.origin_y = 0.0;
  return g;
}

void SearchedLayer::take_changes(std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) {
  cells.clear();
  if (area_) area_->take_new(cells);
  values.assign(cells.size(), 1);
}

void SearchedLayer::snapshot(std::vector<std::uint32_t>& cells, std::vector<std::int8_t>& values) const {
  cells.clear();
  if (area_) area_->snapshot(cells);
  values.assign(cells.size(), 1);
}

void RecentPaths::add(const std::string& robot_id, SimTime stamp, const Vec2& position) {
  auto& p = paths_[robot_id];
  if (!p.empty() && stamp < p.back().stamp) p.clear();
  if (p.empty() || (p.back().position - position).norm() >= config_.spacing_m) p.push_back({stamp, position});
  const SimTime oldest = stamp - SimTime::from_seconds(config_.window_s);
  while (p.size() > 1 && p.front().stamp < oldest) p.pop_front();
  while (p.size() > static_cast<std::size_t>(config_.max_points)) p.pop_front();
}

const std::deque<PathPoint>& RecentPaths::path(const std::string& robot_id) const {
  static const std::deque<PathPoint> kEmpty;
  auto it = paths_.find(robot_id);
  return it == paths_.end() ? kEmpty : it->second;
}

std::vector<Vec2> RecentPaths::positions(const std::string& robot_id) const {
  std::vector<Vec2> out;
  for (const PathPoint& q : path(robot_id)) out.push_back(q.position);
  return out;
}

}  // namespace usar::bridge
