#include "bench/fleet/core/alert_latency.h"

#include <algorithm>

namespace usar::bench::fleet {

void AlertLatency::on_condition(const std::string& robot, std::uint64_t tick, double sim_s, bool holds) {
  Robot& r = robots_[robot];
  if (r.seen && tick < r.newest_tick) return;
  r.seen = true;
  r.newest_tick = tick;
  if (holds && !r.in_run) {
    r.in_run = true;
    r.answered = false;
    r.onset_s = sim_s;
    r.held = sim_s - r.resolved_s < hold_off_s_;
    ++(r.held ? held_runs_ : runs_);
  } else if (!holds && r.in_run) {
    if (!r.answered && !r.held) ++unanswered_runs_;
    r.in_run = false;
  }
}

void AlertLatency::on_alert_raised(std::uint64_t alert_id, const std::string& robot, double raised_sim_s,
                                   double now_sim_s) {
  if (!alerts_seen_.emplace(alert_id, true).second) return;
  lags_.push_back(now_sim_s - raised_sim_s);
  auto it = robots_.find(robot);
  if (it != robots_.end() && it->second.in_run && it->second.held && !it->second.answered) {
    it->second.answered = true;  // raised because something changed during the hold-off: not timed
    return;
  }
  if (it == robots_.end() || !it->second.in_run || it->second.answered) {
    ++unmatched_alerts_;
    return;
  }
  it->second.answered = true;
  latencies_.push_back(now_sim_s - it->second.onset_s);
  stamped_.push_back(raised_sim_s - it->second.onset_s);
}

void AlertLatency::on_alert_resolved(const std::string& robot, double resolved_sim_s) {
  Robot& r = robots_[robot];
  r.resolved_s = std::max(r.resolved_s, resolved_sim_s);
}

void AlertLatency::reset_counts() {
  latencies_.clear();
  stamped_.clear();
  lags_.clear();
  unmatched_alerts_ = unanswered_runs_ = runs_ = held_runs_ = 0;
  for (auto& [id, r] : robots_)
    if (r.in_run && !r.answered) ++(r.held ? held_runs_ : runs_);
}

}  // namespace usar::bench::fleet
