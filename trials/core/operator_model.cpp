#include "trials/core/operator_model.h"

#include <algorithm>
#include <cmath>
#include <functional>

#include "trials/core/sample_stats.h"

namespace usar::trials {

using namespace bridge;

namespace {

constexpr double kMovedM = 0.3;          ///< less than this in no_progress_s is no progress
constexpr double kWallHitWindowS = 300;  ///< "keeps hitting walls": wall_hits stuck alerts within 5 min
constexpr int kClickTries = 5;           ///< a click that lands on or next to an obstacle is made again
constexpr double kClickClearanceM = 0.2; ///< half the robot's width: a waypoint the body can reach

SimTime secs(double s) { return SimTime::from_seconds(s); }

}  // namespace

SimulatedOperator::SimulatedOperator(OperatorProfile p, std::vector<std::string> robots)
    : p_(std::move(p)), robots_(std::move(robots)), rng_(p_.seed), grid_(20.0, 20.0, p_.grid_cell_m),
      load_(OperatorLoad::Params{}, robots_) {}

CommandHeader SimulatedOperator::header(const std::string& robot) {
  return CommandHeader{p_.operator_id + "-" + std::to_string(++sent_), p_.operator_id, robot};
}

bool SimulatedOperator::budget_left(SimTime now) const {
  std::size_t recent = 0;
  for (const SimTime& t : interactions_)
    if (now - t < secs(60.0)) ++recent;
  return recent < static_cast<std::size_t>(p_.max_interactions_per_minute);
}

void SimulatedOperator::spend(SimTime now, std::vector<OperatorCommand>& out, OperatorCommand c) {
  interactions_.push_back(now);
  while (interactions_.size() > 1000) interactions_.pop_front();
  out.push_back(std::move(c));
}

void SimulatedOperator::hold(std::vector<OperatorCommand>& out, OperatorCommand c) { out.push_back(std::move(c)); }

Vec2 SimulatedOperator::click(const Vec2& p) {
  // A person aims at the point; the hand is off by click_sd_m. One who sees the
  // click land on or against an obstacle on the map clicks again.
  for (int i = 0; i < kClickTries; ++i) {
    const Vec2 c{p.x() + rng_.normal() * p_.click_sd_m, p.y() + rng_.normal() * p_.click_sd_m};
    if (!grid_.near_obstacle(c, kClickClearanceM)) return c;
  }
  return p;
}

const RobotView* SimulatedOperator::robot(const OperatorView& v, const std::string& id) const {
  for (const auto& r : v.robots)
    if (r.robot_id == id) return &r;
  return nullptr;
}

bool SimulatedOperator::noticed(const OperatorView& v, std::uint64_t alert_id) const {
  auto seen = alert_seen_.find(alert_id);
  return seen != alert_seen_.end() && v.now - seen->second >= secs(p_.reaction_delay_s);
}

bool SimulatedOperator::given_up(const OperatorView& v, const std::string& robot) const {
  auto it = given_up_until_.find(robot);
  return it != given_up_until_.end() && v.now < it->second;
}

bool SimulatedOperator::no_progress(const OperatorView& v, const RobotView& r) const {
  auto it = progress_.find(r.robot_id);
  if (r.waypoints.empty() || it == progress_.end() || it->second.empty()) return false;
  const auto& hist = it->second;
  if (v.now - hist.front().first < secs(p_.no_progress_s)) return false;
  double moved = 0;
  for (const auto& [t, pos] : hist)
    if (v.now - t <= secs(p_.no_progress_s)) moved = std::max(moved, (pos - r.pose.position()).norm());
  return moved < kMovedM;
}

void SimulatedOperator::update_knowledge(const OperatorView& v) {
  if (grid_.width() != static_cast<std::uint32_t>(std::ceil(v.arena_width / p_.grid_cell_m)) ||
      grid_.height() != static_cast<std::uint32_t>(std::ceil(v.arena_height / p_.grid_cell_m)))
    grid_ = OperatorGrid(v.arena_width, v.arena_height, p_.grid_cell_m);
  if (!first_look_) first_look_ = v.now;
  // The searched-area layer as the bridge keeps it (SearchedArea::look(), the same inputs:
  // the merged map's cells, the robots' poses; where a robot has been counts as searched).
  std::vector<Pose2D> poses;
  for (const auto& r : v.robots) poses.push_back(r.pose);
  const auto fresh = grid_.area().look(v.obstacles, poses, searched_half_fov(p_.camera_fov_deg), p_.search_range_m);
  grid_.inflate(p_.inflation_m);
  for (std::size_t i = 0; i < v.robots.size(); ++i) {
    const RobotView& r = v.robots[i];
    auto seen = last_new_view_.emplace(r.robot_id, v.now).first;
    if (fresh[i] > 0) seen->second = v.now;
    auto& got = yield_[r.robot_id];
    got.emplace_back(v.now, fresh[i]);
    while (!got.empty() && v.now - got.front().first > secs(p_.guide_idle_s)) got.pop_front();
    auto& hist = progress_[r.robot_id];
    hist.emplace_back(v.now, r.pose.position());
    while (!hist.empty() && v.now - hist.front().first > secs(60)) hist.pop_front();
  }
  for (const auto& a : v.open_alerts) {
    alert_seen_.emplace(a.id, v.now);
    if (a.kind != "stuck" || !stuck_seen_.insert(a.id).second) continue;
    if (const RobotView* r = robot(v, a.robot_id)) stuck_watch_[a.id] = {a.robot_id, r->pose.position(), v.now};
  }
  // A stuck robot is free again once it has moved 0.3 m from where its alert found it.
  for (auto it = stuck_watch_.begin(); it != stuck_watch_.end();) {
    const RobotView* r = robot(v, it->second.robot);
    if (r != nullptr && (r->pose.position() - it->second.at).norm() >= kMovedM) {
      free_s_.push_back((v.now - it->second.seen).seconds());
      it = stuck_watch_.erase(it);
    } else {
      ++it;
    }
  }
}

OperatorActivity SimulatedOperator::activity() const { return activity(std::nullopt); }

OperatorActivity SimulatedOperator::activity(std::optional<SimTime> trial_end) const {
  OperatorActivity a = activity_;
  a.stuck_alerts_seen = stuck_seen_.size();
  a.freed = free_s_.size();
  if (trial_end) {
    const Counts& c = counts_.as_of(*trial_end);
    a = c.activity;
    a.stuck_alerts_seen = c.stuck_seen;
    a.freed = c.freed;
  }
  // free_s_ only grows: the robots freed by then are its first `freed` entries.
  a.median_free_s = median(std::vector<double>(free_s_.begin(), free_s_.begin() + static_cast<std::ptrdiff_t>(a.freed)));
  a.load = load_.summary(trial_end ? *trial_end : last_look_at_);
  return a;
}

std::uint64_t SimulatedOperator::commands_decided(std::optional<SimTime> trial_end) const {
  return trial_end ? counts_.as_of(*trial_end).decided : decided_;
}

std::string SimulatedOperator::teleop_next(const OperatorView& v) const {
  // The robot that needs a route most: the fewest waypoints queued, then the
  // one looked at longest ago. With attend_stalled, a robot standing still on
  // its route comes first (on the map it is the one not moving along its path).
  const RobotView* best = nullptr;
  SimTime best_seen;
  bool best_stalled = false;
  for (const auto& id : robots_) {
    const RobotView* r = robot(v, id);
    if (r == nullptr || !r->online || (id == attended_ && robots_.size() > 1) || given_up(v, id)) continue;
    auto it = last_attended_.find(id);
    const SimTime seen = it == last_attended_.end() ? SimTime{} : it->second;
    const bool stalled = p_.attend_stalled && no_progress(v, *r);
    const bool better = best == nullptr || (stalled && !best_stalled) ||
                        (stalled == best_stalled &&
                         (stalled ? seen < best_seen
                                  : r->waypoints.size() < best->waypoints.size() ||
                                        (r->waypoints.size() == best->waypoints.size() && seen < best_seen)));
    if (better) {
      best = r;
      best_seen = seen;
      best_stalled = stalled;
    }
  }
  return best ? best->robot_id : attended_;
}

void SimulatedOperator::choose_attention(const OperatorView& v, std::vector<OperatorCommand>& out) {
  // A robot being freed keeps the operator's attention until it is handed back.
  if (!attended_.empty() && escapes_.count(attended_) != 0) return;
  // The most severe alert the operator has had time to notice takes attention.
  const AlertView* urgent = nullptr;
  for (const auto& a : v.open_alerts) {
    if (handled_alerts_.count(a.id) != 0 || !noticed(v, a.id) || given_up(v, a.robot_id)) continue;
    if (a.kind == "controller_offline" || a.kind == "safe_stop") continue;  // nothing an operator can do from here
    if (urgent == nullptr || a.severity > urgent->severity ||
        (a.severity == urgent->severity && alert_seen_[a.id] < alert_seen_[urgent->id]))
      urgent = &a;
  }
  const bool dwelt = attended_.empty() || v.now - attended_since_ > secs(p_.dwell_s) || given_up(v, attended_);
  std::string next = attended_;
  if (urgent != nullptr) {
    next = urgent->robot_id;
  } else if (p_.policy == Policy::kTeleoperated) {
    // Once the attended robot has a route, move on to one that needs one.
    const RobotView* cur = robot(v, attended_);
    const bool routed = cur != nullptr && cur->waypoints.size() > 1 &&
                        v.now - attended_since_ > secs(p_.reaction_delay_s + p_.decision_period_s);
    if (dwelt || routed) {
      const std::string cand = teleop_next(v);
      const RobotView* c = robot(v, cand);
      if (dwelt || (c != nullptr && (c->waypoints.size() <= 1 || (p_.attend_stalled && no_progress(v, *c)))))
        next = cand;
    }
  } else if (dwelt && !robots_.empty()) {
    // Blending: look at each robot in turn.
    auto it = std::find(robots_.begin(), robots_.end(), attended_);
    next = it == robots_.end() || std::next(it) == robots_.end() ? robots_.front() : *std::next(it);
  }
  if (next != attended_ && budget_left(v.now)) {
    if (!attended_.empty()) last_attended_[attended_] = v.now;
    attended_ = next;
    attended_since_ = v.now;
    spend(v.now, out, SelectCommand{header(next)});
  }
}

std::vector<Vec2> SimulatedOperator::route_to_unsearched(const OperatorView& v, const RobotView& r,
                                                         double min_distance) const {
  if (!p_.region_destinations) return grid_.path_to_frontier(r.pose.position(), min_distance);
  return route_to_best_region(v, r, min_distance);
}

std::vector<Vec2> SimulatedOperator::route_to_best_region(const OperatorView& v, const RobotView& r,
                                                          double min_distance) const {
  // Where the other robots are headed (their last queued waypoint): a person sends robots to
  // different regions.
  std::vector<Vec2> claimed;
  for (const auto& o : v.robots)
    if (o.robot_id != r.robot_id && !o.waypoints.empty()) claimed.push_back(o.waypoints.back());
  return grid_.path_to_best_region(r.pose.position(), min_distance, p_.search_range_m, claimed);
}

bool SimulatedOperator::searched_out(const RobotView& r) const {
  return !grid_.unsearched_within(r.pose.position(), p_.search_range_m);
}

bool SimulatedOperator::open_world() const {
  const double area = static_cast<double>(grid_.explored_cells()) * grid_.cell() * grid_.cell();
  return area >= p_.dense_min_explored_m2 && grid_.obstacle_fraction_explored() < p_.dense_fraction;
}

bool SimulatedOperator::low_yield(const OperatorView& v, const RobotView& r) const {
  if (!first_look_ || v.now - *first_look_ < secs(p_.guide_idle_s)) return false;
  auto it = yield_.find(r.robot_id);
  std::size_t cells = 0;
  if (it != yield_.end())
    for (const auto& [t, n] : it->second) cells += n;
  const double added_m2 = static_cast<double>(cells) * grid_.cell() * grid_.cell();
  return added_m2 < p_.guide_low_yield_m2 || searched_out(r);
}

void SimulatedOperator::send_route(const OperatorView& v, const RobotView& r, const std::vector<Vec2>& path,
                                   std::vector<OperatorCommand>& out) {
  auto points = grid_.route_clicks(path, p_.max_leg_m);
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

void SimulatedOperator::start_escape(const OperatorView& v, const RobotView& r, bool takeover,
                                     std::vector<OperatorCommand>& out) {
  if (!budget_left(v.now)) return;
  Escape e;
  e.started = v.now;
  e.from = r.pose.position();
  e.reverse_until = v.now + secs(p_.escape_reverse_s);
  e.takeover = takeover;
  if (takeover) {
    ModeCommand m;
    m.h = header(r.robot_id);
    m.action = ModeAction::kSetMode;
    m.mode = controller::Mode::kTeleoperated;
    spend(v.now, out, std::move(m));
  }
  if (!r.waypoints.empty() && budget_left(v.now)) {
    WaypointCommand clear;
    clear.h = header(r.robot_id);
    clear.action = WaypointAction::kClear;
    spend(v.now, out, std::move(clear));
  }
  escapes_[r.robot_id] = e;
  guide_pending_.erase(r.robot_id);  // an escape replaces a guidance route
  progress_[r.robot_id].clear();
  run_escape(v, r, out);
}

bool SimulatedOperator::run_escape(const OperatorView& v, const RobotView& r, std::vector<OperatorCommand>& out) {
  auto it = escapes_.find(r.robot_id);
  if (it == escapes_.end()) return false;
  Escape& e = it->second;
  if (v.now < e.reverse_until) {
    // Pull the joystick back: one gesture, held (sent again at every look, within its timeout).
    if (!e.pulled) {
      if (!budget_left(v.now)) return true;
      spend(v.now, out, JoystickCommand{header(r.robot_id), -1.0, 0.0, false});
      e.pulled = true;
      e.reverse_until = v.now + secs(p_.escape_reverse_s);
    } else {
      hold(out, JoystickCommand{header(r.robot_id), -1.0, 0.0, false});
    }
    return true;
  }
  if (!e.routed) {
    if (!budget_left(v.now)) return true;
    hold(out, JoystickCommand{header(r.robot_id), 0.0, 0.0, true});  // letting go ends the gesture
    auto path = grid_.path_away(r.pose.position(), p_.stuck_escape_m);
    if (path.empty()) path = grid_.path_to_frontier(r.pose.position(), p_.stuck_escape_m);
    if (!path.empty()) send_route(v, r, path, out);
    e.routed = true;
    return true;
  }
  if (!r.waypoints.empty() && v.now - e.started < secs(p_.escape_timeout_s)) return true;
  // Two escapes in a row that did not get it moving: leave it for a while and
  // see to the others (a person would; it may be wedged beyond what a route fixes).
  int& failed = failed_escapes_[r.robot_id];
  failed = (r.pose.position() - e.from).norm() < kMovedM ? failed + 1 : 0;
  if (failed >= 2) {
    given_up_until_[r.robot_id] = v.now + secs(p_.give_up_s);
    failed = 0;
  }
  if (e.takeover) {
    if (!budget_left(v.now)) return true;
    ModeCommand m;
    m.h = header(r.robot_id);
    m.action = ModeAction::kSetMode;
    m.mode = controller::Mode::kWeighted;  // hand it back to the blend
    spend(v.now, out, std::move(m));
  }
  escapes_.erase(it);
  return false;
}

void SimulatedOperator::answer_alerts(const OperatorView& v, const RobotView& r, std::vector<OperatorCommand>& out,
                                      const std::function<void(const AlertView&)>& act) {
  for (const auto& a : v.open_alerts) {
    if (a.robot_id != r.robot_id || handled_alerts_.count(a.id) != 0 || !noticed(v, a.id)) continue;
    // Victim alerts are answered by labelling once it is close enough; the rest by acting.
    if (a.kind == "victim_spotted") continue;
    if (!budget_left(v.now)) return;
    handled_alerts_.insert(a.id);
    act(a);
    if (!a.acknowledged && budget_left(v.now)) spend(v.now, out, AlertCommand{header(""), a.id, true, "handled"});
  }
}

bool SimulatedOperator::may_escape(const OperatorView& v, const AlertView& a, const RobotView& r) const {
  return a.kind == "stuck" && escapes_.count(r.robot_id) == 0 && !given_up(v, r.robot_id);
}

void SimulatedOperator::act_teleoperated(const OperatorView& v, const RobotView& r, std::vector<OperatorCommand>& out) {
  answer_alerts(v, r, out, [&](const AlertView& a) {
    if (!may_escape(v, a, r)) return;
    ++activity_.stuck_answered;
    start_escape(v, r, false, out);
  });
  if (escapes_.count(r.robot_id) != 0 || given_up(v, r.robot_id)) return;
  if (no_progress(v, r)) {
    ++activity_.replans;
    start_escape(v, r, false, out);
    return;
  }
  if (r.waypoints.size() > 1) return;
  auto path = route_to_unsearched(v, r, 1.0);
  if (path.empty() && p_.squeeze_inflation_m > 0) {
    // Nowhere new with the full clearance: through a tighter gap, the robot
    // driven straight through it (squeeze_inflation_m), planned and clicked on
    // that grid; the full clearance is back for everything else.
    grid_.inflate(p_.squeeze_inflation_m);
    path = route_to_unsearched(v, r, 1.0);
    const std::size_t before = out.size();
    if (!path.empty()) send_route(v, r, path, out);
    grid_.inflate(p_.inflation_m);
    if (out.size() > before) {
      ++activity_.routes;
      return;
    }
    path.clear();
  }
  if (path.empty()) {
    // Nowhere new to go through what it has seen: turn it on the spot to look
    // around (at most once per no_progress_s for one robot).
    auto last = last_look_.find(r.robot_id);
    if (r.waypoints.empty() && (last == last_look_.end() || v.now - last->second >= secs(p_.no_progress_s))) {
      last_look_[r.robot_id] = v.now;
      looks_[r.robot_id] = LookAround{};
      run_look(v, r, out);
    }
    return;
  }
  const std::size_t before = out.size();
  send_route(v, r, path, out);
  if (out.size() > before) ++activity_.routes;
}

bool SimulatedOperator::run_look(const OperatorView& v, const RobotView& r, std::vector<OperatorCommand>& out) {
  auto it = looks_.find(r.robot_id);
  if (it == looks_.end()) return false;
  LookAround& l = it->second;
  if (!l.started) {
    if (!budget_left(v.now)) return true;
    spend(v.now, out, JoystickCommand{header(r.robot_id), 0.0, 1.0, false});  // full left: turn on the spot
    l.started = true;
    l.until = v.now + secs(p_.look_around_s);
    return true;
  }
  if (v.now < l.until) {
    hold(out, JoystickCommand{header(r.robot_id), 0.0, 1.0, false});
    return true;
  }
  hold(out, JoystickCommand{header(r.robot_id), 0.0, 0.0, true});
  looks_.erase(it);
  return false;
}

void SimulatedOperator::set_param(const OperatorView& v, const std::string& robot, const char* schema,
                                  const char* param, double value, std::vector<OperatorCommand>& out) {
  if (!budget_left(v.now)) return;
  BehaviourCommand b;
  b.h = header(robot);
  b.action = BehaviourAction::kSetParam;
  b.behaviour = "explore";
  b.schema = schema;
  b.param = param;
  b.value = value;
  ++activity_.tuning_commands;
  spend(v.now, out, std::move(b));
}

void SimulatedOperator::tune_blending(const OperatorView& v, const RobotView& r, std::vector<OperatorCommand>& out) {
  // 5.4: in complex worlds the operator lowered avoid-static-obstacles' gain and
  // influence (bolder robots, since the operator frees them when stuck) and the
  // noise gain (waypoints obeyed more directly). Judged from the map, once
  // enough is searched to tell.
  if (tuned_.count(r.robot_id) != 0) return;
  const double area = static_cast<double>(grid_.explored_cells()) * grid_.cell() * grid_.cell();
  if (area < p_.dense_min_explored_m2 || grid_.obstacle_fraction_explored() < p_.dense_fraction) return;
  tuned_.insert(r.robot_id);
  avoid_gain_[r.robot_id] = p_.dense_avoid_gain;
  set_param(v, r.robot_id, "avoid_static_obstacles", "gain", p_.dense_avoid_gain, out);
  set_param(v, r.robot_id, "avoid_static_obstacles", "influence", p_.dense_avoid_influence_m, out);
  set_param(v, r.robot_id, "noise", "gain", p_.dense_noise_gain, out);
}

void SimulatedOperator::act_blending(const OperatorView& v, const RobotView& r, std::vector<OperatorCommand>& out) {
  answer_alerts(v, r, out, [&](const AlertView& a) {
    if (may_escape(v, a, r)) {
      ++activity_.stuck_answered;
      start_escape(v, r, true, out);
      // One that keeps hitting walls is made more careful (5.4: "if the agent
      // tended to run into walls, the operator could increase the gain").
      auto& hits = stucks_[r.robot_id];
      hits.push_back(v.now);
      while (!hits.empty() && v.now - hits.front() > secs(kWallHitWindowS)) hits.pop_front();
      if (static_cast<int>(hits.size()) >= p_.wall_hits) {
        double& gain = avoid_gain_.emplace(r.robot_id, 2.0).first->second;
        gain = std::min(p_.max_avoid_gain, gain * p_.careful_gain_factor);
        set_param(v, r.robot_id, "avoid_static_obstacles", "gain", gain, out);
        hits.clear();
      }
    } else if (a.kind == "confused") {
      ++activity_.confused_answered;
      const auto path = route_to_unsearched(v, r, 2.0);
      if (!path.empty()) send_route(v, r, path, out);
      last_guided_[r.robot_id] = v.now;
    }
  });
  if (escapes_.count(r.robot_id) != 0) return;
  tune_blending(v, r, out);
  // Guidance: a robot whose camera has found nothing new for a while (or, with
  // guide_searched_out, whose neighbourhood is searched out), with no route
  // queued, is sent towards unsearched space.
  auto guided = last_guided_.find(r.robot_id);
  const bool may_guide = guided == last_guided_.end() || v.now - guided->second >= secs(p_.guide_period_s);
  // A guidance route the robot has not finished within guide_timeout_s is taken back.
  auto pending = guide_pending_.find(r.robot_id);
  if (pending != guide_pending_.end() && r.waypoints.empty()) {
    guide_pending_.erase(pending);
  } else if (pending != guide_pending_.end() && p_.guide_timeout_s > 0 &&
             v.now - pending->second >= secs(p_.guide_timeout_s)) {
    if (!budget_left(v.now)) return;
    WaypointCommand clear;
    clear.h = header(r.robot_id);
    clear.action = WaypointAction::kClear;
    spend(v.now, out, std::move(clear));
    guide_pending_.erase(pending);
    return;
  }
  if (!r.waypoints.empty() || !may_guide) return;
  if (v.now - last_new_view_[r.robot_id] >= secs(p_.guide_idle_s) || (p_.guide_searched_out && searched_out(r))) {
    guide(v, r, &SimulatedOperator::route_to_unsearched, out);
    return;
  }
  // Open worlds: the robot the autonomy keeps in searched space is sent to the region no other
  // robot is headed for, judged from the whole searched-area layer.
  if (p_.guide_open_worlds && open_world() && low_yield(v, r))
    guide(v, r, &SimulatedOperator::route_to_best_region, out);
}

void SimulatedOperator::guide(const OperatorView& v, const RobotView& r, Planner plan,
                              std::vector<OperatorCommand>& out) {
  const auto path = (this->*plan)(v, r, 2.0);
  last_guided_[r.robot_id] = v.now;
  if (path.empty()) return;
  ++activity_.guidance_routes;
  send_route(v, r, path, out);
  guide_pending_[r.robot_id] = v.now;
}

std::vector<OperatorCommand> SimulatedOperator::decide(const OperatorView& v) {
  std::vector<OperatorLoad::OpenAlert> open;
  for (const AlertView& a : v.open_alerts) open.push_back({a.id, a.robot_id, a.kind, a.raised_at});
  load_.on_look(v.now, open);
  last_look_at_ = v.now;
  std::vector<OperatorCommand> out = decide_commands(v);
  for (const OperatorCommand& c : out) load_.on_command(v.now, c);
  decided_ += out.size();
  counts_.record(v.now, Counts{activity_, decided_, stuck_seen_.size(), free_s_.size()});
  return out;
}

std::vector<OperatorCommand> SimulatedOperator::decide_commands(const OperatorView& v) {
  std::vector<OperatorCommand> out;
  update_knowledge(v);
  choose_attention(v, out);
  const RobotView* r = robot(v, attended_);
  if (r == nullptr || !r->online) return out;
  // After switching robots the operator first needs time to take in the new view.
  if (v.now - attended_since_ < secs(p_.reaction_delay_s)) return out;
  label_visible_victims(v, *r, out);
  if (run_escape(v, *r, out) || run_look(v, *r, out)) return out;
  if (p_.policy == Policy::kTeleoperated)
    act_teleoperated(v, *r, out);
  else
    act_blending(v, *r, out);
  return out;
}

}  // namespace usar::trials
