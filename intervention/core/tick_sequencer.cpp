#include "intervention/core/tick_sequencer.h"

#include <type_traits>

namespace usar::intervention {

namespace {

// A robot's streams, in the order missing() names what a tick lacks.
enum Stream : std::size_t { kFrame, kCommand, kStatus, kCandidates, kState };

std::vector<lockstep::TickStream> streams(const TickSequencer::Periods& p) {
  return {{"frame", 1}, {"command", 1}, {"status", p.status_every}, {"candidates", p.candidates_every},
          {"actuator state", p.state_every}};
}

}  // namespace

// Released robot by robot: frame, actuator states, statuses, candidates, then the command.
TickSequencer::TickSequencer(Periods p)
    : seq_(streams(p), {kFrame, kState, kStatus, kCandidates, kCommand}, "victim registry", p.registry_delay) {}

bool TickSequencer::hold(const Input& in) {
  return std::visit(
      [&](const auto& v) -> bool {
        using T = std::decay_t<decltype(v)>;
        if constexpr (std::is_same_v<T, FrameInput>) {
          return seq_.hold(kFrame, v.robot_id, v.tick, in);
        } else if constexpr (std::is_same_v<T, CommandInput>) {
          return seq_.hold(kCommand, v.robot_id, v.tick, in);
        } else if constexpr (std::is_same_v<T, StatusInput>) {
          return seq_.hold(kStatus, v.robot_id, v.tick, in);
        } else if constexpr (std::is_same_v<T, CandidatesInput>) {
          return seq_.hold(kCandidates, v.robot_id, v.tick, in);
        } else if constexpr (std::is_same_v<T, SimStateInput>) {
          return seq_.hold(kState, v.robot_id, v.tick, in);
        } else if constexpr (std::is_same_v<T, ClockInput>) {
          return seq_.hold_shared(v.tick, in);
        } else if constexpr (std::is_same_v<T, RegistryInput>) {
          seq_.delayed_progress().on_record(v.sequence);
          if (v.removed) return false;
          return seq_.hold_delayed(v.decided, v.victim_id, in);
        } else {
          return false;  // no tick: alert commands, liveliness, the fleet
        }
      },
      in);
}

}  // namespace usar::intervention
