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

std::vector<std::uint32_t> RegistryPublisher::on_candidates(const std::string& robot, Tick tick,
                                                            std::vector<Candidate> candidates, SimTime now) {
  if (!order_) return registry_.on_candidates(robot, candidates, now);
  // Lockstep: in (tick, robot) order, stamped with the candidates' tick, so the registry is the
  // same in every run (the controllers apply it at a fixed delay after that tick).
  std::vector<std::uint32_t> changed;
  order_->add(robot, tick, std::move(candidates));
  for (auto& b : order_->release())
    for (std::uint32_t id : registry_.on_candidates(b.robot, b.data, tick_start(b.tick, profile_.sim.clock.tick_s)))
      changed.push_back(id);
  if (order_->stale_releases() != stale_releases_logged_) warn_stale_release();
  return changed;
}

void RegistryPublisher::publish_changes(const std::vector<std::uint32_t>& ids, FleetKnowledge& knowledge) {
  for (std::uint32_t id : ids) publish_victim(id, knowledge);
  if (order_) publish_progress(false);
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
  const VictimRecord* r = registry_.find(id);
  if (!r) return;
  knowledge.set_victim({r->id, r->label});
  const auto m = to_msg(*r);
  if (const std::uint64_t seq = writer_.write_sequenced(m)) sequence_ = seq;
  console_.forward<msg::VictimRecord_PubSubType>(kChRegistry, m, false, std::to_string(id));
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
