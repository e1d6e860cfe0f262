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
  Event e;
  e.at = now;
  e.look = true;
  for (const OpenAlert& a : open)
    if (p_.help_kinds.count(a.kind) != 0) e.open.push_back(a);
  events_.push_back(std::move(e));
}

void OperatorLoad::on_command(SimTime now, const bridge::OperatorCommand& c) {
  if (!reaches_robot(bridge::kind_of(c))) return;
  const std::string& robot = bridge::header(c).robot_id;
  if (std::find(robots_.begin(), robots_.end(), robot) == robots_.end()) return;
  Event e;
  e.at = now;
  e.robot_id = robot;
  events_.push_back(std::move(e));
}

void OperatorLoad::replay(const Event& e, Tally& t) const {
  const SimTime now = e.at;
  if (e.look) {
    std::set<std::uint64_t> open_ids;
    for (const OpenAlert& a : e.open) {
      open_ids.insert(a.id);
      if (t.known.insert(a.id).second)
        t.waiting.emplace(a.id, Waiting{a.robot_id, a.raised_at.ns < 0 ? now : std::min(a.raised_at, now)});
    }
    for (auto it = t.waiting.begin(); it != t.waiting.end();) {
      if (open_ids.count(it->first) != 0) {
        ++it;
        continue;
      }
      t.waits_s.push_back((now - it->second.raised_at).seconds());
      ++t.cleared;
      it = t.waiting.erase(it);
    }
    return;
  }
  const std::string& robot = e.robot_id;
  for (auto it = t.waiting.begin(); it != t.waiting.end();) {
    if (it->second.robot_id != robot) {
      ++it;
      continue;
    }
    t.waits_s.push_back((now - it->second.raised_at).seconds());
    ++t.answered;
    it = t.waiting.erase(it);
  }
  auto last = t.last_command.find(robot);
  if (last == t.last_command.end()) {
    t.stretches_s.push_back(now.seconds());  // from the trial's start
    t.last_command.emplace(robot, now);
    return;
  }
  const double gap = (now - last->second).seconds();
  if (gap > p_.merge_s) t.stretches_s.push_back(gap);
  last->second = now;
}

OperatorLoadSummary OperatorLoad::summary(SimTime end) const {
  Tally t;
  for (const Event& e : events_)
    if (e.at <= end) replay(e, t);  // what the operator saw or sent after the end does not count
  OperatorLoadSummary s;
  s.help_alerts = t.known.size();
  s.answered = t.answered;
  s.cleared_first = t.cleared;
  s.open_at_end = t.waiting.size();
  s.wait_median_s = median(t.waits_s);
  s.wait_p90_s = quantile(t.waits_s, 0.9);
  std::vector<double> stretches = t.stretches_s;
  for (const std::string& r : robots_) {
    auto it = t.last_command.find(r);
    stretches.push_back(std::max(0.0, (end - (it == t.last_command.end() ? SimTime{} : it->second)).seconds()));
  }
  if (!stretches.empty()) {
    s.neglect_mean_s = std::accumulate(stretches.begin(), stretches.end(), 0.0) / static_cast<double>(stretches.size());
    s.neglect_max_s = *std::max_element(stretches.begin(), stretches.end());
  }
  return s;
}

}  // namespace usar::trials
