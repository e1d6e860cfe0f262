#include "intervention/core/alert_manager.h"

#include <algorithm>
#include <cmath>

namespace usar::intervention {

namespace {

std::string at_text(SimTime t) { return format_number(std::round(t.seconds() * 10) / 10) + " s"; }

Severity one_level_up(Severity s) {
  switch (s) {
    case Severity::kInfo: return Severity::kWarning;
    case Severity::kWarning: return Severity::kCritical;
    case Severity::kCritical: return Severity::kCritical;
  }
  return Severity::kCritical;
}

}  // namespace

const char* alert_state_name(AlertState s) {
  switch (s) {
    case AlertState::kRaised: return "raised";
    case AlertState::kAcknowledged: return "acknowledged";
    case AlertState::kResolved: return "resolved";
  }
  return "raised";
}

const char* alert_event_name(AlertEventKind k) {
  switch (k) {
    case AlertEventKind::kRaised: return "raised";
    case AlertEventKind::kAcknowledged: return "acknowledged";
    case AlertEventKind::kResolved: return "resolved";
    case AlertEventKind::kEscalated: return "escalated";
  }
  return "raised";
}

void AlertManager::update(const std::string& robot, const RecogniserConfig& rc, RecogniserEffect effect,
                          const Verdict& v, Tick tick, SimTime now, std::vector<AlertEvent>& events,
                          const Recogniser* recogniser) {
  Track& t = tracks_[{robot, rc.name}];
  if (t.has_tick && tick < t.tick) return;
  if (t.has_tick && tick == t.tick) {
    // Another verdict for the same cycle replaces the previous one.
    t.holding = t.holding_before;
    t.absent = t.absent_before;
  } else {
    t.holding_before = t.holding;
    t.absent_before = t.absent;
    t.tick = tick;
    t.has_tick = true;
  }
  const int raise_after = std::max(1, rc.raise_after_cycles);
  const int clear_after = std::max(1, rc.clear_after_cycles);
  if (v.undetermined && !v.active) return;  // no evidence either way: counts nothing
  if (v.active) {
    ++t.holding;
    t.absent = 0;
  } else {
    t.holding = 0;
    ++t.absent;
  }
  if (effect == RecogniserEffect::kEscalate) {
    if (v.active && t.holding >= raise_after) escalate(robot, rc, v, now, events);
    return;
  }
  if (v.active) {
    if (t.open_alert || t.suppressed || t.holding < raise_after) return;
    if (t.holding_off && now - t.hold_since < SimTime::from_seconds(rc.hold_off_s) &&
        !(recogniser != nullptr && recogniser->changed(t.hold_evidence, v))) {
      if (!t.held_now) ++held_off_;
      t.held_now = true;  // nothing new: the operator saw this alert already
      return;
    }
    t.holding_off = false;
    t.held_now = false;
    Alert a;
    a.id = next_id_++;
    a.robot_id = robot;
    a.recogniser = rc.name;
    a.kind = rc.type;
    a.severity = rc.severity;
    a.message = v.message;
    a.evidence = v.evidence;
    a.raised_tick = tick;
    a.raised_at = now;
    t.open_alert = a.id;
    open_by_robot_[robot].insert(a.id);
    const Alert& stored = alerts_[a.id] = std::move(a);
    events.push_back({AlertEventKind::kRaised, now, "auto", "", stored});
    return;
  }
  if (t.suppressed && t.absent >= clear_after) {
    t.suppressed = false;
    t.absent = 0;
  }
  if (t.held_now && t.absent >= clear_after) {
    t.held_now = false;  // the held-off alert would have resolved itself now: the hold-off runs again
    t.hold_since = now;
  }
  if (!t.open_alert || t.absent < clear_after) return;
  auto it = alerts_.find(*t.open_alert);
  t.open_alert.reset();
  t.absent = 0;
  if (it != alerts_.end() && it->second.open()) {
    resolve_locked(it->second, "auto", "", now, events);
    t.holding_off = rc.hold_off_s > 0.0;
    t.hold_since = now;
    t.hold_evidence = it->second.evidence;
  }
}

void AlertManager::escalate(const std::string& robot, const RecogniserConfig& rc, const Verdict& v, SimTime now,
                            std::vector<AlertEvent>& events) {
  for (std::uint64_t id : v.escalate) {
    auto it = alerts_.find(id);
    if (it == alerts_.end()) continue;
    Alert& a = it->second;
    if (!a.open() || a.robot_id != robot) continue;
    if (std::find(a.escalated_by.begin(), a.escalated_by.end(), rc.name) != a.escalated_by.end()) continue;
    a.escalated_by.push_back(rc.name);
    if (a.severity >= rc.severity) continue;  // already as urgent as this recogniser may make it
    a.severity = std::min(one_level_up(a.severity), rc.severity);
    ++a.escalations;
    a.message += "; ESCALATED to " + std::string(severity_name(a.severity)) + ": " + v.message;
    for (const auto& e : v.evidence) a.evidence.push_back({rc.name + "." + e.name, e.value});
    events.push_back({AlertEventKind::kEscalated, now, rc.name, "", a});
  }
}

Alert* AlertManager::command_target(std::uint64_t id, const std::string& operator_id, const char* needs,
                                    CommandOutcome& out) {
  auto it = alerts_.find(id);
  if (it == alerts_.end()) {
    out.reason = "there is no alert #" + std::to_string(id) +
                 (id >= next_id_ || id == 0 ? " (no alert with that id was ever raised)"
                                            : " (it was resolved and has since been forgotten: only the newest " +
                                                  std::to_string(resolved_history_) + " resolved alerts are kept)");
    return nullptr;
  }
  out.robot_id = it->second.robot_id;
  if (operator_id.empty()) {
    out.reason = std::string(needs) + " the operator's id (operator_id is empty)";
    return nullptr;
  }
  return &it->second;
}

CommandOutcome AlertManager::acknowledge(std::uint64_t id, const std::string& operator_id, const std::string& note,
                                         SimTime now, std::vector<AlertEvent>& events) {
  CommandOutcome out;
  Alert* found = command_target(id, operator_id, "an acknowledgement needs", out);
  if (found == nullptr) return out;
  Alert& a = *found;
  if (a.state == AlertState::kResolved) {
    out.reason = "alert #" + std::to_string(id) + " is already resolved (by " + a.resolved_by + " at " +
                 at_text(a.resolved_at) + "); there is nothing to acknowledge";
    return out;
  }
  if (a.state == AlertState::kAcknowledged) {
    out.reason = "alert #" + std::to_string(id) + " was already acknowledged by " + a.acknowledged_by + " at " +
                 at_text(a.acknowledged_at);
    return out;
  }
  a.state = AlertState::kAcknowledged;
  a.acknowledged_by = operator_id;
  a.acknowledged_at = now;
  events.push_back({AlertEventKind::kAcknowledged, now, operator_id, note, a});
  out.accepted = true;
  return out;
}

CommandOutcome AlertManager::resolve(std::uint64_t id, const std::string& operator_id, const std::string& note,
                                     SimTime now, std::vector<AlertEvent>& events) {
  CommandOutcome out;
  Alert* found = command_target(id, operator_id, "resolving an alert needs", out);
  if (found == nullptr) return out;
  Alert& a = *found;
  if (a.state == AlertState::kResolved) {
    out.reason = "alert #" + std::to_string(id) + " is already resolved (by " + a.resolved_by + " at " +
                 at_text(a.resolved_at) + ")";
    return out;
  }
  auto t = tracks_.find({a.robot_id, a.recogniser});
  if (t != tracks_.end() && t->second.open_alert == id) {
    t->second.open_alert.reset();
    // The operator dealt with it: while the condition still holds, do not raise it again.
    t->second.suppressed = t->second.holding > 0;
    t->second.absent = 0;
  }
  resolve_locked(a, operator_id, note, now, events);
  out.accepted = true;
  return out;
}

void AlertManager::resolve_locked(Alert& a, const std::string& by, const std::string& note, SimTime now,
                                  std::vector<AlertEvent>& events) {
  a.state = AlertState::kResolved;
  a.resolved_at = now;
  a.resolved_by = by;
  auto r = open_by_robot_.find(a.robot_id);
  if (r != open_by_robot_.end()) {
    r->second.erase(a.id);
    if (r->second.empty()) open_by_robot_.erase(r);
  }
  events.push_back({AlertEventKind::kResolved, now, by, note, a});
  retain(a.id);
}

void AlertManager::retain(std::uint64_t resolved_id) {
  resolved_order_.push_back(resolved_id);
  while (resolved_order_.size() > static_cast<std::size_t>(resolved_history_)) {
    const std::uint64_t old = resolved_order_.front();
    resolved_order_.pop_front();
    alerts_.erase(old);
    retired_.push_back(old);
  }
}

void AlertManager::restore(const std::vector<Alert>& alerts, std::uint64_t min_next_id) {
  tracks_.clear();
  alerts_.clear();
  open_by_robot_.clear();
  resolved_order_.clear();
  retired_.clear();
  next_id_ = std::max<std::uint64_t>(1, min_next_id);
  std::vector<const Alert*> resolved;
  for (const Alert& a : alerts) next_id_ = std::max(next_id_, a.id + 1);
  for (const Alert& a : alerts) {
    const Alert& stored = alerts_[a.id] = a;
    if (stored.open()) {
      Track& t = tracks_[{stored.robot_id, stored.recogniser}];
      if (!t.open_alert || *t.open_alert < stored.id) t.open_alert = stored.id;
      open_by_robot_[stored.robot_id].insert(stored.id);
    } else {
      resolved.push_back(&stored);
    }
  }
  // An operator resolved the newest alert of a condition that may still hold:
  // as before the restart, it is not raised again until it has cleared.
  std::map<TrackKey, const Alert*> newest;
  for (const auto& [id, a] : alerts_) {
    const Alert*& n = newest[{a.robot_id, a.recogniser}];
    if (n == nullptr || n->id < a.id) n = &a;
  }
  for (const auto& [key, a] : newest) {
    if (!a->open() && a->resolved_by != "auto") tracks_[key].suppressed = true;
    if (!a->open() && a->resolved_by == "auto") {  // its hold-off runs on from the resolve
      Track& t = tracks_[key];
      t.holding_off = true;
      t.hold_since = a->resolved_at;
      t.hold_evidence = a->evidence;
    }
  }
  std::sort(resolved.begin(), resolved.end(), [](const Alert* x, const Alert* y) {
    return x->resolved_at != y->resolved_at ? x->resolved_at < y->resolved_at : x->id < y->id;
  });
  std::vector<std::uint64_t> drop;
  const std::size_t keep = static_cast<std::size_t>(resolved_history_);
  for (std::size_t i = 0; i < resolved.size(); ++i) {
    if (resolved.size() - i > keep)
      drop.push_back(resolved[i]->id);  // never published by this process: just forget it
    else
      resolved_order_.push_back(resolved[i]->id);
  }
  for (std::uint64_t id : drop) alerts_.erase(id);
}

std::vector<std::uint64_t> AlertManager::take_retired() {
  std::vector<std::uint64_t> out;
  out.swap(retired_);
  return out;
}

const Alert* AlertManager::find(std::uint64_t id) const {
  auto it = alerts_.find(id);
  return it == alerts_.end() ? nullptr : &it->second;
}

std::vector<const Alert*> AlertManager::open_alerts(const std::string& robot) const {
  std::vector<const Alert*> out;
  auto r = open_by_robot_.find(robot);
  if (r == open_by_robot_.end()) return out;
  for (std::uint64_t id : r->second) {
    auto it = alerts_.find(id);
    if (it != alerts_.end()) out.push_back(&it->second);
  }
  return out;
}

}  // namespace usar::intervention
