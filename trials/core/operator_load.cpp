#include "trials/core/operator_load.h"

#include <algorithm>
#include <numeric>

#include "trials/core/sample_stats.h"

namespace usar::trials {

namespace {

/// Commands that reach the robot's controller (the bridge forwards them on rt/usar/robot/*).
bool reaches_robot(bridge::CommandKind k) {
  using K = bridge::CommandKind;
  return k == K::kJoystick || k == K::kWaypoints || k == K::kBehaviour || k == K::kMode || k == K::kEstop;
}

}  // namespace

OperatorLoad::OperatorLoad(Params p, std::vector<std::string> robot_ids)
    : p_(std::move(p)), robots_(std::move(robot_ids)) {}

void OperatorLoad::on_look(SimTime now, const std::vector<OpenAlert>& open) {
  std::set<std::uint64_t> open_ids;
  for (const OpenAlert& a : open) {
    if (p_.help_kinds.count(a.kind) == 0) continue;
    open_ids.insert(a.id);
    if (known_.insert(a.id).second)
      waiting_.emplace(a.id, Waiting{a.robot_id, a.raised_at.ns < 0 ? now : std::min(a.raised_at, now)});
  }
  for (auto it = waiting_.begin(); it != waiting_.end();) {
    if (open_ids.count(it->first) != 0) {
      ++it;
      continue;
    }
    waits_s_.push_back((now - it->second.raised_at).seconds());
    ++cleared_;
    it = waiting_.erase(it);
  }
}

void OperatorLoad::on_command(SimTime now, const bridge::OperatorCommand& c) {
  if (!reaches_robot(bridge::kind_of(c))) return;
  const std::string& robot = bridge::header(c).robot_id;
  if (std::find(robots_.begin(), robots_.end(), robot) == robots_.end()) return;
  for (auto it = waiting_.begin(); it != waiting_.end();) {
    if (it->second.robot_id != robot) {
      ++it;
      continue;
    }
    waits_s_.push_back((now - it->second.raised_at).seconds());
    ++answered_;
    it = waiting_.erase(it);
  }
  auto last = last_command_.find(robot);
  if (last == last_command_.end()) {
    stretches_s_.push_back(now.seconds());  // from the trial's start
    last_command_.emplace(robot, now);
    return;
  }
  const double gap = (now - last->second).seconds();
  if (gap > p_.merge_s) stretches_s_.push_back(gap);
  last->second = now;
}

OperatorLoadSummary OperatorLoad::summary(SimTime end) const {
  OperatorLoadSummary s;
  s.help_alerts = known_.size();
  s.answered = answered_;
  s.cleared_first = cleared_;
  s.open_at_end = waiting_.size();
  std::vector<double> waits = waits_s_;
  s.wait_median_s = median(waits);
  s.wait_p90_s = quantile(waits, 0.9);
  std::vector<double> stretches = stretches_s_;
  for (const std::string& r : robots_) {
    auto it = last_command_.find(r);
    // A command after `end` (the trial's end, when the operator looked on past it) closes nothing here.
    stretches.push_back(std::max(0.0, (end - (it == last_command_.end() ? SimTime{} : it->second)).seconds()));
  }
  if (!stretches.empty()) {
    s.neglect_mean_s = std::accumulate(stretches.begin(), stretches.end(), 0.0) / static_cast<double>(stretches.size());
    s.neglect_max_s = *std::max_element(stretches.begin(), stretches.end());
  }
  return s;
}

}  // namespace usar::trials
