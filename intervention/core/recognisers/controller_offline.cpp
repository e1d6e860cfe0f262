#include "intervention/core/recognisers/controller_offline.h"

#include <algorithm>
#include <cmath>

namespace usar::intervention {

RecogniserTypeInfo ControllerOfflineRecogniser::type_info() {
  RecogniserTypeInfo t;
  t.type = "controller_offline";
  t.description =
      "The robot's controller lost DDS liveliness (within qos.state.lease_s), answers ticks more than `max_tick_lag` "
      "behind the clock, or never reported within `startup_grace_s`.";
  t.default_severity = Severity::kCritical;
  t.default_raise_after = 1;
  t.default_clear_after = 5;
  t.params = {
      {"max_tick_lag", 20.0, 1.0, 1e6, "ticks", "status or commands this many ticks behind the clock count as offline",
       true},
      {"startup_grace_s", 10.0, 0.0, 3600.0, "s", "how long a robot may go without any controller report at first"},
  };
  return t;
}

ControllerOfflineRecogniser::ControllerOfflineRecogniser(const ParamSet& p)
    : max_tick_lag_(static_cast<Tick>(p.get_or("max_tick_lag", 20))),
      startup_grace_(SimTime::from_seconds(p.get_or("startup_grace_s", 10))) {}

Verdict ControllerOfflineRecogniser::evaluate(const PerceptionMemory& m, const SharedKnowledge& shared) const {
  Verdict v;
  if (m.empty()) {
    v.undetermined = true;
    return v;
  }
  const ControllerLink& link = m.controller;
  const Tick sim_tick = std::max(shared.tick, m.newest().tick);
  const SimTime now = std::max(shared.now, m.newest().stamp);
  const std::string fix = "; restart its controller (usar_controller --robots " + m.robot_id() +
                          "); meanwhile the simulation holds the robot still";
  auto s1 = [](double x) { return format_number(std::round(x * 10) / 10); };
  if (link.has_status && !link.alive) {
    const double since = std::max(0.0, (now - link.lost_at).seconds());
    v.active = true;
    v.message = m.robot_id() + "'s controller is offline: its DDS liveliness lapsed (lease " +
                format_number(shared.liveliness_lease_s) + " s) " + s1(since) + " s ago, last status for tick " +
                std::to_string(link.last_status_tick) + fix;
    v.evidence = {{"liveliness", 0.0},
                  {"last_answer_tick", static_cast<double>(link.last_answer_tick())},
                  {"tick_lag", static_cast<double>(sim_tick > link.last_answer_tick() ? sim_tick - link.last_answer_tick() : 0)},
                  {"lost_s", since}};
    return v;
  }
  if (link.has_status || link.has_command) {
    // In lockstep the sim's barrier holds the clock for a silent controller
    // (and counts the timeouts); liveliness above still catches a dead one.
    if (shared.lockstep) return v;
    const Tick answered = link.last_answer_tick();
    const Tick lag = sim_tick > answered ? sim_tick - answered : 0;
    if (lag <= max_tick_lag_) return v;
    v.active = true;
    v.message = m.robot_id() + "'s controller stopped answering the clock: its newest answer is for tick " +
                std::to_string(answered) + ", " + std::to_string(lag) + " ticks (" +
                s1(static_cast<double>(lag) * shared.tick_period_s) + " s) behind the simulation" + fix;
    v.evidence = {{"liveliness", 1.0},
                  {"last_answer_tick", static_cast<double>(answered)},
                  {"tick_lag", static_cast<double>(lag)}};
    return v;
  }
  const SimTime known = now - m.first_seen();
  if (known <= startup_grace_) {
    v.undetermined = true;  // no controller heard yet: too early to tell
    return v;
  }
  v.active = true;
  v.message = "no controller has reported for " + m.robot_id() + " in the " + s1(known.seconds()) +
              " s since the simulation started it" + fix;
  v.evidence = {{"liveliness", 0.0}, {"silent_s", known.seconds()}};
  return v;
}

}  // namespace usar::intervention
