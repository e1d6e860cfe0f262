#include "intervention/core/recognisers/safe_stop.h"

#include <algorithm>

namespace usar::intervention {

RecogniserTypeInfo SafeStopRecogniser::type_info() {
  RecogniserTypeInfo t;
  t.type = "safe_stop";
  t.description = "The simulation safe-stopped the robot because its velocity commands lapsed.";
  t.default_severity = Severity::kCritical;
  t.default_raise_after = 1;
  t.default_clear_after = 5;
  t.params = {
      {"stale_ticks", 20.0, 1.0, 1e6, "ticks", "sim states this far behind the newest tick are ignored", true},
  };
  return t;
}

SafeStopRecogniser::SafeStopRecogniser(const ParamSet& p)
    : stale_ticks_(static_cast<Tick>(p.get_or("stale_ticks", 20))) {}

Verdict SafeStopRecogniser::evaluate(const PerceptionMemory& m, const SharedKnowledge& shared) const {
  Verdict v;
  const SimActuatorState& a = m.actuator;
  if (!a.known) {
    v.undetermined = true;
    return v;
  }
  if (!a.safe_stopped) return v;
  const Tick newest = std::max(shared.tick, m.empty() ? Tick{0} : m.newest().tick);
  if (newest > a.tick && newest - a.tick > stale_ticks_) return v;
  const Tick since = a.tick > a.last_command_tick ? a.tick - a.last_command_tick : 0;
  v.active = true;
  v.message = "the simulation safe-stopped " + m.robot_id() + " (" +
              (a.stop_reason.empty() ? std::string("its velocity commands lapsed") : a.stop_reason) +
              "): its controller's commands are not arriving; check that controller";
  v.evidence = {{"last_command_tick", static_cast<double>(a.last_command_tick)},
                {"ticks_without_command", static_cast<double>(since)}};
  return v;
}

}  // namespace usar::intervention
