#include "intervention/core/tick_sequencer.h"

#include <algorithm>
#include <type_traits>

namespace usar::intervention {

TickSequencer::TickSequencer(Periods p) : p_(p) {
  p_.status_every = std::max(1, p_.status_every);
  p_.candidates_every = std::max(1, p_.candidates_every);
  p_.state_every = std::max(1, p_.state_every);
}

void TickSequencer::set_team(std::vector<std::string> robots) {
  std::sort(robots.begin(), robots.end());
  team_ = std::move(robots);
}

bool TickSequencer::hold(const Input& in) {
  // A robot's input of tick t into its slot. A released tick's: a repeat (dropped, true) or, if
  // the tick went without it, late (counted, handed over: false).
  auto keep = [&](auto RobotTick::*slot, const auto& v) -> bool {
    if (v.tick < next_) {
      if (!forced_ticks_.count(v.tick)) return true;
      ++late_;
      return false;
    }
    held_[v.tick].robots[v.robot_id].*slot = v;
    return true;
  };
  return std::visit(
      [&](const auto& v) -> bool {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, FrameInput>) {
          return keep(&RobotTick::frame, v);
        } else if constexpr (std::is_same_v<T, CommandInput>) {
          return keep(&RobotTick::command, v);
        } else if constexpr (std::is_same_v<T, StatusInput>) {
          return keep(&RobotTick::status, v);
        } else if constexpr (std::is_same_v<T, CandidatesInput>) {
          return keep(&RobotTick::candidates, v);
        } else if constexpr (std::is_same_v<T, SimStateInput>) {
          return keep(&RobotTick::state, v);
        } else if constexpr (std::is_same_v<T, ClockInput>) {
          if (v.tick < next_) return false;  // after its tick's frames: it changes nothing then
          held_[v.tick].clock.push_back(v);
          return true;
        } else if constexpr (std::is_same_v<T, RegistryInput>) {
          registry_.on_record(v.sequence);
          if (v.removed) return false;
          const Tick due_at = v.decided + p_.registry_delay;
          if (due_at < next_) {
            ++late_;
            return false;
          }
          registry_due_.emplace(std::make_pair(due_at, v.victim_id), v);
          return true;
        } else {
          return false;  // no tick: alert commands, liveliness, the fleet
        }
      },
      in);
}

bool TickSequencer::complete(std::string* why) const {
  if (team_.empty()) {
    if (why) *why = "the team (world info)";
    return false;
  }
  bool ok = true;
  auto lack = [&](const std::string& what) {
    ok = false;
    if (why) *why += (why->empty() ? "" : ", ") + what;
  };
  const Tick t = next_;
  const auto h = held_.find(t);
  for (const auto& id : team_) {
    const RobotTick* r = nullptr;
    if (h != held_.end()) {
      const auto it = h->second.robots.find(id);
      if (it != h->second.robots.end()) r = &it->second;
    }
    if (!r || !r->frame) lack(id + " frame");
    if (!r || !r->command) lack(id + " command");
    if (due(t, p_.status_every) && (!r || !r->status)) lack(id + " status");
    if (due(t, p_.candidates_every) && (!r || !r->candidates)) lack(id + " candidates");
    if (due(t, p_.state_every) && (!r || !r->state)) lack(id + " actuator state");
    if (!ok && !why) return false;
  }
  if (t >= p_.registry_delay && registry_.has_progress() && !registry_.complete_through(t - p_.registry_delay))
    lack("victim registry through tick " + std::to_string(t - p_.registry_delay));
  if (why && !ok) *why = "tick " + std::to_string(t) + ": " + *why;
  return ok;
}

std::string TickSequencer::missing() const {
  std::string why;
  complete(&why);
  return why;
}

bool TickSequencer::release(std::vector<Input>& out, bool force) {
  const Tick t = next_;
  if (team_.empty() || !complete(nullptr)) {
    if (!force || team_.empty()) return false;
    ++forced_;
    forced_ticks_.insert(t);
  }
  while (!registry_due_.empty() && registry_due_.begin()->first.first <= t) {
    out.emplace_back(registry_due_.begin()->second);
    registry_due_.erase(registry_due_.begin());
  }
  const auto h = held_.find(t);
  if (h != held_.end()) {
    for (const auto& c : h->second.clock) out.emplace_back(c);
    // Robot by robot in id order (a map's order), the team's and any other that sent something.
    for (auto& [id, r] : h->second.robots) {
      if (r.frame) out.emplace_back(*r.frame);
      if (r.state) out.emplace_back(*r.state);
      if (r.status) out.emplace_back(*r.status);
      if (r.candidates) out.emplace_back(*r.candidates);
      if (r.command) out.emplace_back(*r.command);
    }
    held_.erase(h);
  }
  ++next_;
  return true;
}

}  // namespace usar::intervention
