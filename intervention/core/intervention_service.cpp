#include "intervention/core/intervention_service.h"

#include <algorithm>
#include <stdexcept>
#include <utility>

#include "intervention/core/recogniser_types.h"

namespace usar::intervention {

RegistryInput registry_input(const RegistryRecord& r) {
  RegistryInput in;
  in.victim_id = r.victim_id;
  in.position = r.position;
  in.label = r.label;
  return in;
}

StatusInput status_input(const RobotStatus& s, std::string writer) {
  StatusInput in;
  in.robot_id = s.robot_id;
  in.writer = std::move(writer);
  in.tick = s.tick;
  in.stamp = s.stamp;
  in.mode = s.mode;
  in.operator_input_age = s.operator_input_age;
  return in;
}

void ServiceOutput::clear() {
  alerts.clear();
  kinds.clear();
  retired.clear();
  attention.clear();
  replies.clear();
  warnings.clear();
}

InterventionService::InterventionService(const InterventionConfig& cfg, AlertJournal* journal, double lease_s)
    : cfg_(cfg),
      journal_(journal),
      depth_(static_cast<std::size_t>(std::max(1, cfg.memory_cycles))),
      alerts_(cfg.resolved_history),
      compact_at_bytes_(static_cast<std::uint64_t>(std::max(4, cfg.journal_compact_kib)) * 1024u) {
  shared_.liveliness_lease_s = lease_s;
  std::set<std::string> names;
  for (const auto& rc : cfg.recognisers) {
    if (!names.insert(rc.name).second)
      throw std::invalid_argument("recogniser name '" + rc.name + "' is configured twice");
    if (!rc.enabled) continue;
    Configured c;
    c.config = rc;
    c.recogniser = make_recogniser(rc);
    c.effect = find_recogniser_type(rc.type)->effect;
    depth_ = std::max(depth_, c.recogniser->cycles_needed());
    recognisers_.push_back(std::move(c));
  }
  // Escalating recognisers act on the alerts the others raised in the same cycle.
  std::stable_partition(recognisers_.begin(), recognisers_.end(),
                        [](const Configured& c) { return c.effect == RecogniserEffect::kRaise; });
}

std::vector<std::string> InterventionService::recogniser_names() const {
  std::vector<std::string> out;
  for (const auto& c : recognisers_) out.push_back(c.config.name);
  return out;
}

const PerceptionMemory* InterventionService::memory(const std::string& robot_id) const {
  auto it = robots_.find(robot_id);
  return it == robots_.end() ? nullptr : &it->second.memory;
}

std::optional<Tick> InterventionService::evaluated_through() const {
  std::optional<Tick> through;
  for (const auto& [id, r] : robots_) {
    if (r.memory.empty()) return std::nullopt;
    const Tick newest = r.memory.newest().tick;
    if (!r.newest_evaluated && newest == 0) return std::nullopt;
    const Tick t = r.newest_evaluated ? newest : newest - 1;
    through = through ? std::min(*through, t) : t;
  }
  return through;
}

InterventionService::Robot& InterventionService::robot(const std::string& id) {
  auto it = robots_.find(id);
  if (it != robots_.end()) return it->second;
  Robot r;
  r.memory = PerceptionMemory(id, depth_);
  return robots_.emplace(id, std::move(r)).first->second;
}

void InterventionService::restore(const JournalReplay& replay, ServiceOutput& out) {
  for (const auto& p : replay.problems) out.warnings.push_back("alert journal: " + p);
  alerts_.restore(replay.alerts, replay.max_alert_id + 1);
  for (const Alert& a : journal_keep_set(replay, 0)) {
    Alert& n = newest_of_track_[{a.robot_id, a.recogniser}];
    if (n.id < a.id) n = a;
  }
  // Open alerts of recognisers this profile no longer runs would never clear.
  std::vector<AlertEvent> events;
  std::vector<std::uint64_t> orphans;
  for (const auto& [id, a] : alerts_.alerts()) {
    if (!a.open()) continue;
    const bool configured = std::any_of(recognisers_.begin(), recognisers_.end(),
                                        [&name = a.recogniser](const Configured& c) { return c.config.name == name; });
    if (!configured) orphans.push_back(id);
  }
  for (const auto& [id, a] : alerts_.alerts()) {
    out.alerts.push_back(a);
    out.kinds.push_back(a.open() ? AlertEventKind::kRaised : AlertEventKind::kResolved);
  }
  for (std::uint64_t id : orphans) {
    const Alert* a = alerts_.find(id);
    out.warnings.push_back("alert #" + std::to_string(id) + " (" + a->recogniser + ", " + a->robot_id +
                           ") was open, but no enabled recogniser '" + a->recogniser +
                           "' is configured any more: resolved");
    alerts_.resolve(id, "auto", "recogniser '" + a->recogniser + "' is no longer configured", shared_.now, events);
  }
  emit(events, out);
  for (const auto& [id, a] : alerts_.alerts())
    if (a.open()) update_attention(robot(a.robot_id), out);
}

MemoryCycle memory_cycle(const FrameInput& in) {
  MemoryCycle c;
  c.tick = in.tick;
  c.stamp = in.stamp;
  c.pose = in.pose;
  c.measured_linear = in.linear;
  c.measured_angular = in.angular;
  c.fiducials = in.fiducials;
  return c;
}

void InterventionService::on_frame(const FrameInput& in, ServiceOutput& out) {
  shared_.now = std::max(shared_.now, in.stamp);
  shared_.tick = std::max(shared_.tick, in.tick);
  Robot& r = robot(in.robot_id);
  PerceptionMemory& m = r.memory;
  const bool first = m.empty();
  if (!first && in.tick <= m.newest().tick) return;  // repeated (lockstep start) or reordered frame
  if (!first && !r.newest_evaluated) {
    evaluate(r, out);  // the previous cycle closes without a command
    r.newest_evaluated = true;
  }
  m.push(memory_cycle(in));
  r.newest_evaluated = false;
  if (r.pending) {
    if (r.pending->tick == in.tick) {
      m.set_command(in.tick, r.pending->velocity);
      r.pending.reset();
      evaluate(r, out);
      r.newest_evaluated = true;
    } else if (r.pending->tick < in.tick) {
      r.pending.reset();
    }
  }
  if (first) update_attention(r, out);
}

void InterventionService::on_command(const CommandInput& in, ServiceOutput& out) {
  Robot& r = robot(in.robot_id);
  ControllerLink& link = r.memory.controller;
  link.last_command_tick = link.has_command ? std::max(link.last_command_tick, in.tick) : in.tick;
  link.has_command = true;
  PerceptionMemory& m = r.memory;
  if (m.empty() || in.tick > m.newest().tick) {
    r.pending = in;  // its frame has not arrived yet
    return;
  }
  if (!m.set_command(in.tick, in.velocity)) return;  // too old to matter
  if (m.newest().tick == in.tick && !r.newest_evaluated) {
    evaluate(r, out);
    r.newest_evaluated = true;
  }
}

void InterventionService::on_status(const StatusInput& in, ServiceOutput& out) {
  Robot& r = robot(in.robot_id);
  ControllerLink& link = r.memory.controller;
  if (link.writer != in.writer) {
    if (!link.writer.empty()) {
      auto it = writer_robots_.find(link.writer);
      if (it != writer_robots_.end()) {
        it->second.erase(in.robot_id);
        if (it->second.empty()) writer_robots_.erase(it);
      }
    }
    link.writer = in.writer;
    writer_robots_[in.writer].insert(in.robot_id);
  }
  const bool was_dead = link.has_status && !link.alive;
  link.has_status = true;
  link.alive = true;  // it just wrote
  link.last_status_tick = std::max(link.last_status_tick, in.tick);
  link.last_status_stamp = std::max(link.last_status_stamp, in.stamp);
  link.mode = in.mode;
  link.operator_input_age = in.operator_input_age;
  if (was_dead) update_attention(r, out);
}

void InterventionService::on_writer_liveliness(const WriterLivelinessInput& in, ServiceOutput& out) {
  auto it = writer_robots_.find(in.writer);
  if (it == writer_robots_.end()) return;
  for (const std::string& id : it->second) {
    Robot& r = robot(id);
    ControllerLink& link = r.memory.controller;
    if (link.alive == in.alive) continue;
    link.alive = in.alive;
    if (!in.alive) link.lost_at = std::max(shared_.now, r.memory.empty() ? SimTime{} : r.memory.newest().stamp);
    evaluate(r, out);  // now, not at the next frame: the same cycle again
    update_attention(r, out);
  }
}

void InterventionService::on_sim_state(const SimStateInput& in, ServiceOutput&) {
  SimActuatorState& a = robot(in.robot_id).memory.actuator;
  if (a.known && in.tick < a.tick) return;
  a.known = true;
  a.tick = in.tick;
  a.safe_stopped = in.safe_stopped;
  a.stop_reason = in.stop_reason;
  a.last_command_tick = in.last_command_tick;
}

void InterventionService::on_candidates(const CandidatesInput& in, ServiceOutput&) {
  PerceptionMemory& m = robot(in.robot_id).memory;
  SimTime stamp = SimTime::from_seconds(static_cast<double>(in.tick) * shared_.tick_period_s);
  for (std::size_t i = 0; i < m.size(); ++i)
    if (m.ago(i).tick == in.tick) stamp = m.ago(i).stamp;
  if (m.has_objects && stamp < m.objects_stamp) return;
  m.objects_of_interest = in.objects;
  m.objects_stamp = stamp;
  m.has_objects = true;
}

void InterventionService::on_registry(const RegistryInput& in, ServiceOutput&) {
  if (in.removed || in.label == VictimLabel::kUnknown) {
    shared_.registry.erase(in.victim_id);
    return;
  }
  shared_.registry[in.victim_id] = LabelledVictim{in.victim_id, in.position, in.label};
}

void InterventionService::on_clock(const ClockInput& in, ServiceOutput&) {
  shared_.has_clock = true;
  shared_.tick = std::max(shared_.tick, in.tick);
  shared_.now = std::max(shared_.now, in.stamp);
  if (in.tick_period_s > 0.0) shared_.tick_period_s = in.tick_period_s;
  shared_.lockstep = in.lockstep;
}

void InterventionService::on_fleet(const FleetInput& in, ServiceOutput& out) {
  if (in.controlled_robot == shared_.controlled_robot) return;
  const std::string before = shared_.controlled_robot;
  shared_.controlled_robot = in.controlled_robot;
  for (const std::string& id : {before, in.controlled_robot}) {
    if (id.empty()) continue;
    auto it = robots_.find(id);
    if (it != robots_.end()) update_attention(it->second, out);
  }
}

void InterventionService::on_alert_command(const AlertCommandInput& in, ServiceOutput& out) {
  CommandReplyOutput reply;
  reply.command_id = in.command_id;
  reply.operator_id = in.operator_id;
  reply.stamp = shared_.now;
  std::vector<AlertEvent> events;
  if (in.command_id.empty()) {
    reply.reason = "the command has no command_id, so its reply could not be matched to it";
  } else if (in.action == AlertAction::kUnknown) {
    reply.reason = "unknown alert action (allowed: acknowledge, resolve)";
  } else {
    const CommandOutcome o = in.action == AlertAction::kAcknowledge
                                 ? alerts_.acknowledge(in.alert_id, in.operator_id, in.note, shared_.now, events)
                                 : alerts_.resolve(in.alert_id, in.operator_id, in.note, shared_.now, events);
    reply.accepted = o.accepted;
    reply.reason = o.reason;
    reply.robot_id = o.robot_id;
  }
  emit(events, out);
  if (!reply.robot_id.empty()) {
    auto it = robots_.find(reply.robot_id);
    if (it != robots_.end()) update_attention(it->second, out);
  }
  out.replies.push_back(std::move(reply));
}

void InterventionService::evaluate(Robot& r, ServiceOutput& out) {
  PerceptionMemory& m = r.memory;
  if (m.empty()) return;
  const Tick tick = m.newest().tick;
  const SimTime now = m.newest().stamp;
  auto refresh_open = [&] {
    m.open_alerts.clear();
    for (const Alert* a : alerts_.open_alerts(m.robot_id()))
      m.open_alerts.push_back({a->id, a->recogniser, a->kind, a->severity, a->raised_at,
                               a->state == AlertState::kAcknowledged});
  };
  refresh_open();
  std::vector<AlertEvent> events;
  bool refreshed = false;
  for (const Configured& c : recognisers_) {
    if (c.effect == RecogniserEffect::kEscalate && !refreshed) {
      refresh_open();
      refreshed = true;
    }
    const Verdict v = c.recogniser->evaluate(m, shared_);
    alerts_.update(m.robot_id(), c.config, c.effect, v, tick, now, events, c.recogniser.get());
  }
  emit(events, out);
  update_attention(r, out);
}

void InterventionService::emit(std::vector<AlertEvent>& events, ServiceOutput& out) {
  std::set<std::string> robots;
  for (const AlertEvent& e : events) {
    if (journal_ != nullptr) {
      try {
        journal_->append(e);
      } catch (const std::exception& ex) {
        ++journal_failures_;
        out.warnings.push_back(std::string("alert #") + std::to_string(e.alert.id) +
                               " was not journaled (it will not survive a restart): " + ex.what());
      }
    }
    out.alerts.push_back(e.alert);
    out.kinds.push_back(e.kind);
    robots.insert(e.alert.robot_id);
    Alert& n = newest_of_track_[{e.alert.robot_id, e.alert.recogniser}];
    if (n.id <= e.alert.id) n = e.alert;
  }
  if (!events.empty()) compact_journal_if_due(out);
  for (std::uint64_t id : alerts_.take_retired()) out.retired.push_back(id);
  for (const std::string& id : robots) {
    auto it = robots_.find(id);
    if (it != robots_.end()) update_attention(it->second, out);
  }
}

void InterventionService::compact_journal_if_due(ServiceOutput& out) {
  if (journal_ == nullptr || journal_->size_bytes() <= compact_at_bytes_) return;
  std::map<std::uint64_t, Alert> all;
  for (const auto& [track, a] : newest_of_track_) all[a.id] = a;
  for (const auto& [id, a] : alerts_.alerts()) all[id] = a;
  std::vector<Alert> alerts;
  alerts.reserve(all.size());
  for (auto& [id, a] : all) alerts.push_back(std::move(a));
  const std::uint64_t threshold = static_cast<std::uint64_t>(std::max(4, cfg_.journal_compact_kib)) * 1024u;
  try {
    journal_->compact(journal_keep_set(alerts, cfg_.resolved_history));
    ++journal_compactions_;
  } catch (const std::exception& ex) {
    out.warnings.push_back(std::string("the alert journal was not compacted (appending to it as it is): ") + ex.what());
  }
  // What must be kept may itself be large: compact again only once the file doubled past it.
  compact_at_bytes_ = std::max(threshold, 2 * journal_->size_bytes());
}

void InterventionService::update_attention(Robot& r, ServiceOutput& out) {
  const ControllerLink& link = r.memory.controller;
  const bool alive = !(link.has_status && !link.alive);
  const SimTime now = r.memory.empty() ? shared_.now : std::max(shared_.now, r.memory.newest().stamp);
  AttentionState s = assess_attention(r.memory.robot_id(), alerts_.open_alerts(r.memory.robot_id()), alive,
                                      !shared_.controlled_robot.empty() && shared_.controlled_robot == r.memory.robot_id(),
                                      now);
  if (r.published_attention && s.same_as(r.attention)) return;
  r.published_attention = true;
  r.attention = s;
  out.attention.push_back(std::move(s));
}

}  // namespace usar::intervention
