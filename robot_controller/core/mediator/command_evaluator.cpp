#include "robot_controller/core/mediator/command_evaluator.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>

#include "robot_controller/core/drive.h"

namespace usar::controller {

const char* source_name(CommandSource s) {
  switch (s) {
    case CommandSource::kAutonomy: return "autonomy";
    case CommandSource::kJoystick: return "joystick";
    case CommandSource::kWaypoints: return "waypoints";
  }
  return "?";
}

int CommandEvaluator::predict(const Velocity& cmd, Vec2* points) const {
  const int n = std::clamp(cfg_.samples, 1, kMaxSamples);
  for (int k = 1; k <= n; ++k) {
    const double t = cfg_.horizon_s * k / n;
    const double w = cmd.angular;
    if (std::abs(w) < 1e-9) {
      points[k - 1] = {cmd.linear * t, 0.0};
    } else {
      const double r = cmd.linear / w;
      points[k - 1] = {r * std::sin(w * t), r * (1.0 - std::cos(w * t))};
    }
  }
  return n;
}

double CommandEvaluator::clearance(const Vec2& local, const EvaluationScene& scene, bool use_map) const {
  double best = std::numeric_limits<double>::infinity();
  const double reach = local.norm() + cfg_.clearance_m;  // returns farther than this cannot be within clearance
  if (scene.obstacles != nullptr) {
    for (const ObstacleReturn& r : scene.near != nullptr ? *scene.near : scene.obstacles->returns()) {
      if (r.range > reach) continue;
      const double dx = r.x() - local.x(), dy = r.y() - local.y();
      const double d2 = dx * dx + dy * dy;
      if (d2 < best * best) best = std::sqrt(d2);
    }
  }
  if (use_map && scene.map != nullptr) {
    // What the laser cannot see now: the robot's own map (cells with value > 0).
    const Vec2 w = scene.pose.to_world(local);
    const GridGeometry& g = scene.map->geometry();
    const double rad = cfg_.clearance_m;
    const int x0 = static_cast<int>(std::floor((w.x() - rad - g.origin_x) / g.resolution));
    const int x1 = static_cast<int>(std::floor((w.x() + rad - g.origin_x) / g.resolution));
    const int y0 = static_cast<int>(std::floor((w.y() - rad - g.origin_y) / g.resolution));
    const int y1 = static_cast<int>(std::floor((w.y() + rad - g.origin_y) / g.resolution));
    for (int y = std::max(0, y0); y <= std::min(g.height - 1, y1); ++y)
      for (int x = std::max(0, x0); x <= std::min(g.width - 1, x1); ++x) {
        const auto i = static_cast<std::uint32_t>(y * g.width + x);
        if (scene.map->value(x, y) <= 0) continue;
        const Vec2 c = g.centre(i);
        const double d = (c - w).norm();
        if (d < best) best = d;
      }
  }
  return best;
}

Evaluation CommandEvaluator::evaluate(const ActionVector& v, bool reverse, const EvaluationScene& scene,
                                      bool unquestioned, CommandSource source,
                                      std::vector<EvaluatorNote>& notes) const {
  Evaluation e;
  e.vector = v;
  if (!cfg_.enabled || v.is_zero() || !v.is_finite()) return e;
  const Velocity cmd = to_velocity(v, drive_, reverse);
  Vec2 path[kMaxSamples];
  const int n = predict(cmd, path);
  double fov_min = -kPi, fov_max = kPi;
  if (scene.obstacles != nullptr) {
    fov_min = scene.obstacles->angle_min();
    fov_max = scene.obstacles->angle_max();
  }
  // Outside the laser's field of view (the usual 180 deg laser: behind the robot).
  const bool half_plane = fov_min <= -kPi / 2 + 1e-6 && fov_max >= kPi / 2 - 1e-6 && fov_max - fov_min <= kPi + 1e-6;
  auto unseen = [&](const Vec2& p) {
    if (p.squaredNorm() < 1e-12) return false;
    if (half_plane) return p.x() < 0.0;
    const double b = std::atan2(p.y(), p.x());
    return b < fov_min || b > fov_max;
  };
  e.clearance_now = scene.obstacles != nullptr ? scene.obstacles->nearest() : std::numeric_limits<double>::infinity();
  bool path_unseen = false;
  for (int k = 0; k < n; ++k) path_unseen = path_unseen || unseen(path[k]);
  if (path_unseen) e.clearance_now = std::min(e.clearance_now, clearance({0.0, 0.0}, scene, true));
  e.clearance_predicted = std::numeric_limits<double>::infinity();
  for (int k = 0; k < n; ++k) e.clearance_predicted = std::min(e.clearance_predicted, clearance(path[k], scene, unseen(path[k])));
  e.too_close = e.clearance_predicted < cfg_.clearance_m && e.clearance_predicted < e.clearance_now - cfg_.tolerance_m;
  if (scene.object_of_interest) {
    const Vec2 q = scene.pose.to_local(*scene.object_of_interest);
    e.interest_now = q.norm();
    e.interest_predicted = (q - path[n - 1]).norm();
    e.away = e.interest_predicted > e.interest_now + cfg_.tolerance_m;
  }
  if (!e.too_close && !e.away) return e;
  if (e.too_close) e.factor *= cfg_.obstacle_factor;
  if (e.away) e.factor *= cfg_.away_factor;
  if (!unquestioned) {
    const double m = e.factor * std::min(v.magnitude(), drive_.full_speed_magnitude);
    e.vector = ActionVector::polar(m, v.orientation());
  }
  const char* tail = unquestioned ? " [override: reported, not applied]" : "";
  if (e.too_close && notes.size() < notes.capacity()) {
    EvaluatorNote& note = notes.emplace_back();
    note.source = source;
    note.reason = EvaluatorReason::kTooCloseToObstacle;
    note.factor = cfg_.obstacle_factor;
    note.applied = !unquestioned;
    std::snprintf(note.message, sizeof note.message,
                  "%s: within %.1f s it would pass %.2f m from an obstacle (limit %.2f m, now %.2f m): magnitude x%.2f%s",
                  source_name(source), cfg_.horizon_s, e.clearance_predicted, cfg_.clearance_m,
                  std::min(e.clearance_now, 99.0), cfg_.obstacle_factor, tail);
  }
  if (e.away && notes.size() < notes.capacity()) {
    EvaluatorNote& note = notes.emplace_back();
    note.source = source;
    note.reason = EvaluatorReason::kAwayFromObjectOfInterest;
    note.factor = cfg_.away_factor;
    note.applied = !unquestioned;
    std::snprintf(note.message, sizeof note.message,
                  "%s: leads away from the unidentified object of interest at (%.2f, %.2f) (%.2f m -> %.2f m): "
                  "magnitude x%.2f%s",
                  source_name(source), scene.object_of_interest->x(), scene.object_of_interest->y(), e.interest_now,
                  e.interest_predicted, cfg_.away_factor, tail);
  }
  return e;
}

}  // namespace usar::controller
