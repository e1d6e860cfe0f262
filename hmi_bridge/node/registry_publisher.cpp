#include "hmi_bridge/node/registry_publisher.h"

#include "common/core/log.h"
#include "hmi_bridge/convert/bridge_convert.h"
#include "hmi_bridge/core/periodic_schedule.h"

namespace usar::bridge {

RegistryPublisher::RegistryPublisher(const Profile& profile, dds::Participant& participant, ConsoleServer& console)
    : profile_(profile),
      console_(console),
      writer_(participant, dds::topic::kVictimRegistry),
      registry_(profile.hmi.victim_merge_distance_m) {
  if (profile.sim.clock.mode == sim::ClockMode::kLockstep) order_.emplace(profile.robot_ids());
}

RegistryChanges RegistryPublisher::on_candidates(const std::string& robot, Tick tick, std::vector<Candidate> candidates,
                                                 SimTime now) {
  std::vector<std::uint32_t> changed;
  if (!order_) {
    changed = registry_.on_candidates(robot, candidates, now);
  } else {
    // Lockstep: in (tick, robot) order, stamped with the candidates' tick, so the registry is the
    // same in every run (the controllers apply it at a fixed delay after that tick).
    order_->add(robot, tick, std::move(candidates));
    for (auto& b : order_->release())
      for (std::uint32_t id : registry_.on_candidates(b.robot, b.data, tick_start(b.tick, profile_.sim.clock.tick_s)))
        changed.push_back(id);
    if (order_->stale_releases() != stale_releases_logged_) warn_stale_release();
  }
  RegistryChanges out;
  for (std::uint32_t id : changed)
    if (const VictimRecord* r = registry_.find(id)) out.records.push_back(*r);
  if (order_ && order_->released_any()) {
    out.progress = true;
    out.through = order_->released_through();
  }
  return out;
}

void RegistryPublisher::publish_changes(const RegistryChanges& changes, FleetKnowledge& knowledge) {
  for (const VictimRecord& r : changes.records) publish_record(r, knowledge);
  // As publish_progress(false), with the tick released then (sequence_: the newest record written).
  if (progress_ && changes.progress) progress_->publish(changes.through, sequence_, false);
}

void RegistryPublisher::warn_stale_release() {
  stale_releases_logged_ = order_->stale_releases();
  if (!report_stale_release(stale_releases_logged_)) return;
  std::string who;
  for (const auto& [robot, t] : order_->newest()) who += " " + robot + "@" + (t ? std::to_string(*t) : std::string("none"));
  log::warn("hmi") << "victim candidates released without waiting for every robot (" << stale_releases_logged_
                   << " time(s)); newest tick per robot:" << who;
}

void RegistryPublisher::publish_victim(std::uint32_t id, FleetKnowledge& knowledge) {
  if (const VictimRecord* r = registry_.find(id)) publish_record(*r, knowledge);
}

void RegistryPublisher::publish_record(const VictimRecord& r, FleetKnowledge& knowledge) {
  knowledge.set_victim({r.id, r.label});
  const auto m = to_msg(r);
  if (const std::uint64_t seq = writer_.write_sequenced(m)) sequence_ = seq;
  console_.forward<msg::VictimRecord_PubSubType>(kChRegistry, m, false, std::to_string(r.id));
}

void RegistryPublisher::publish_progress(bool again) {
  // Nothing is decided before every robot reported its first candidates: no progress yet (a
  // "through 0" then would let a reader take tick 0 as decided).
  if (progress_ && order_->released_any()) progress_->publish(order_->released_through(), sequence_, again);
}

SimTime RegistryPublisher::decision_time(SimTime now) const {
  return order_ ? tick_start(order_->released_through(), profile_.sim.clock.tick_s) : now;
}

std::vector<foxglove::VictimViz> RegistryPublisher::viz() const {
  std::vector<foxglove::VictimViz> out;
  for (const auto& [id, v] : registry_.records()) out.push_back({id, v.position, v.label});
  return out;
}

}  // namespace usar::bridge
