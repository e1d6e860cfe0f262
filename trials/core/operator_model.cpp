#include "trials/core/operator_model.h"

#include <algorithm>
#include <cmath>

namespace usar::trials {

using namespace bridge;

SimulatedOperator::SimulatedOperator(OperatorProfile p, std::vector<std::string> robots)
    : p_(std::move(p)), robots_(std::move(robots)), rng_(p_.seed), grid_(20.0, 20.0, p_.grid_cell_m) {}

CommandHeader SimulatedOperator::header(const std::string& robot) {
  return CommandHeader{p_.operator_id + "-" + std::to_string(++sent_), p_.operator_id, robot};
}

bool SimulatedOperator::budget_left(SimTime now) const {
  const SimTime window = SimTime::from_seconds(60.0);
  std::size_t recent = 0;
  for (const SimTime& t : interactions_)
    if (now - t < window) ++recent;
  return recent < static_cast<std::size_t>(p_.max_interactions_per_minute);
}

void SimulatedOperator::spend(SimTime now, std::vector<OperatorCommand>& out, OperatorCommand c) {
  interactions_.push_back(now);
  while (interactions_.size() > 1000) interactions_.pop_front();
  out.push_back(std::move(c));
}

Vec2 SimulatedOperator::click(const Vec2& p) {
  return {p.x() + rng_.normal() * p_.click_sd_m, p.y() + rng_.normal() * p_.click_sd_m};
}

const RobotView* SimulatedOperator::robot(const OperatorView& v, const std::string& id) const {
  for (const auto& r : v.robots)
    if (r.robot_id == id) return &r;
  return nullptr;
}

void SimulatedOperator::update_knowledge(const OperatorView& v) {
  if (grid_.width() != static_cast<std::uint32_t>(std::ceil(v.arena_width / p_.grid_cell_m)) ||
      grid_.height() != static_cast<std::uint32_t>(std::ceil(v.arena_height / p_.grid_cell_m)))
    grid_ = OperatorGrid(v.arena_width, v.arena_height, p_.grid_cell_m);
  grid_.clear_obstacles();
  for (const Vec2& o : v.obstacles) grid_.mark_obstacle(o);
  grid_.inflate(p_.inflation_m);
  for (const auto& r : v.robots) {
    grid_.mark_explored(r.pose.position(), p_.label_range_m);
    auto& hist = progress_[r.robot_id];
    hist.emplace_back(v.now, r.pose.position());
    while (!hist.empty() && v.now - hist.front().first > SimTime::from_seconds(60)) hist.pop_front();
  }
  for (const auto& a : v.open_alerts) alert_seen_.emplace(a.id, v.now);
}

void SimulatedOperator::choose_attention(const OperatorView& v, std::vector<OperatorCommand>& out) {
  // The most severe alert the operator has had time to notice takes attention.
  const AlertView* urgent = nullptr;
  for (const auto& a : v.open_alerts) {
    if (handled_alerts_.count(a.id) != 0) continue;
    auto seen = alert_seen_.find(a.id);
    if (seen == alert_seen_.end() || v.now - seen->second < SimTime::from_seconds(p_.reaction_delay_s)) continue;
    if (a.kind == "controller_offline" || a.kind == "safe_stop") continue;  // nothing an operator can do from here
    if (urgent == nullptr || a.severity > urgent->severity ||
        (a.severity == urgent->severity && alert_seen_[a.id] < alert_seen_[urgent->id]))
      urgent = &a;
  }
  std::string next = attended_;
  if (urgent != nullptr) {
    next = urgent->robot_id;
  } else if (p_.policy == Policy::kTeleoperated &&
             (attended_.empty() || v.now - attended_since_ > SimTime::from_seconds(p_.dwell_s))) {
    next = robots_[next_robot_++ % robots_.size()];
  } else if (attended_.empty() && !robots_.empty()) {
    next = robots_.front();
  }
  if (next != attended_ && budget_left(v.now)) {
    attended_ = next;
    attended_since_ = v.now;
    spend(v.now, out, SelectCommand{header(next)});
  }
}

void SimulatedOperator::send_route(const OperatorView& v, const RobotView& r, const std::vector<Vec2>& path,
                                   std::vector<OperatorCommand>& out) {
  auto points = thin_path(path, p_.waypoint_spacing_m);
  if (static_cast<int>(points.size()) > p_.max_route_waypoints) points.resize(static_cast<std::size_t>(p_.max_route_waypoints));
  for (const Vec2& w : points) {
    if (!budget_left(v.now)) return;
    WaypointCommand c;
    c.h = header(r.robot_id);
    c.action = WaypointAction::kAdd;
    c.points.push_back(click(w));  // one right-click per waypoint, as at the console
    spend(v.now, out, std::move(c));
  }
}

void SimulatedOperator::label_visible_victims(const OperatorView& v, const RobotView& r,
                                              std::vector<OperatorCommand>& out) {
  for (const Blob& b : v.attended_blobs) {
    if (b.colour != BlobColour::kGreen && b.colour != BlobColour::kBlue) continue;
    if (b.range > p_.label_range_m) continue;
    const Vec2 seen = r.pose.to_world({b.range * std::cos(b.bearing), b.range * std::sin(b.bearing)});
    const VictimView* best = nullptr;
    double best_d = 0.75;
    for (const auto& vic : v.victims) {
      const double d = (vic.position - seen).norm();
      if (d < best_d) {
        best_d = d;
        best = &vic;
      }
    }
    if (best == nullptr || labelled_.count(best->id) != 0) continue;
    const VictimLabel want = b.colour == BlobColour::kGreen ? VictimLabel::kReal : VictimLabel::kNegative;
    if (best->label == want) {
      labelled_.insert(best->id);  // already right (e.g. the robot classified it at 1 m)
      continue;
    }
    if (!budget_left(v.now)) return;
    labelled_.insert(best->id);
    spend(v.now, out, LabelCommand{header(""), best->id, want});
  }
}

void SimulatedOperator::act_teleoperated(const OperatorView& v, const RobotView& r, std::vector<OperatorCommand>& out) {
  auto& hist = progress_[r.robot_id];
  const bool stalled = !r.waypoints.empty() && !hist.empty() &&
                       v.now - hist.front().first >= SimTime::from_seconds(p_.no_progress_s) &&
                       [&] {
                         double moved = 0;
                         for (const auto& [t, p] : hist)
                           if (v.now - t <= SimTime::from_seconds(p_.no_progress_s))
                             moved = std::max(moved, (p - r.pose.position()).norm());
                         return moved < 0.3;
                       }();
  if (stalled && budget_left(v.now)) {
    WaypointCommand clear;
    clear.h = header(r.robot_id);
    clear.action = WaypointAction::kClear;
    spend(v.now, out, std::move(clear));
    hist.clear();
    // Back out of whatever holds it: a route to any free cell a little way off.
    const Vec2 here = r.pose.position();
    auto path = grid_.path_to(here, [&](int x, int y) { return (grid_.centre(x, y) - here).norm() >= p_.stuck_escape_m; });
    if (!path.empty()) send_route(v, r, path, out);
    return;
  }
  if (r.waypoints.size() > 1) return;
  const auto path = grid_.path_to_frontier(r.pose.position());
  if (!path.empty()) send_route(v, r, path, out);
}

void SimulatedOperator::act_blending(const OperatorView& v, const RobotView& r, std::vector<OperatorCommand>& out) {
  for (const auto& a : v.open_alerts) {
    if (a.robot_id != r.robot_id || handled_alerts_.count(a.id) != 0) continue;
    auto seen = alert_seen_.find(a.id);
    if (seen == alert_seen_.end() || v.now - seen->second < SimTime::from_seconds(p_.reaction_delay_s)) continue;
    if (!budget_left(v.now)) return;
    if (a.kind == "stuck") {
      const Vec2 here = r.pose.position();
      auto path = grid_.path_to(here, [&](int x, int y) { return (grid_.centre(x, y) - here).norm() >= p_.stuck_escape_m; });
      if (!path.empty()) send_route(v, r, path, out);
      // Stuck again and again here: make the robot bolder, as the thesis's operator did (5.4).
      if (++stuck_count_[r.robot_id] % 2 == 0 && budget_left(v.now)) {
        double& gain = avoid_gain_.emplace(r.robot_id, 2.0).first->second;
        gain = std::max(p_.min_avoid_gain, gain * p_.gain_step);
        BehaviourCommand b;
        b.h = header(r.robot_id);
        b.action = BehaviourAction::kSetParam;
        b.behaviour = "explore";
        b.schema = "avoid_static_obstacles";
        b.param = "gain";
        b.value = gain;
        spend(v.now, out, std::move(b));
      }
    } else if (a.kind == "confused") {
      const auto path = grid_.path_to_frontier(r.pose.position());
      if (!path.empty()) send_route(v, r, path, out);
    }
    // Victim alerts are answered by labelling (below) once it is close enough; the rest needs no action.
    if (a.kind == "victim_spotted") continue;
    handled_alerts_.insert(a.id);
    if (!a.acknowledged && budget_left(v.now)) spend(v.now, out, AlertCommand{header(""), a.id, true, "handled"});
  }
}

std::vector<OperatorCommand> SimulatedOperator::decide(const OperatorView& v) {
  std::vector<OperatorCommand> out;
  update_knowledge(v);
  choose_attention(v, out);
  const RobotView* r = robot(v, attended_);
  if (r == nullptr || !r->online) return out;
  // After switching robots the operator first needs time to take in the new view.
  if (v.now - attended_since_ < SimTime::from_seconds(p_.reaction_delay_s)) return out;
  label_visible_victims(v, *r, out);
  if (p_.policy == Policy::kTeleoperated)
    act_teleoperated(v, *r, out);
  else
    act_blending(v, *r, out);
  return out;
}

}  // namespace usar::trials
