#pragma once

#include "intervention/core/recogniser.h"

namespace usar::intervention {

/// safe stop: the simulation stopped the robot because its velocity commands
/// lapsed (sim.command_timeout_s), as it reports on rt/usar/sim_robot_state.
/// A robot that never received a command is not "safe-stopped" (it was never
/// driven). Sim states more than `stale_ticks` behind the newest tick are ignored.
class SafeStopRecogniser final : public Recogniser {
 public:
  static RecogniserTypeInfo type_info();
  explicit SafeStopRecogniser(const ParamSet& p);

  Verdict evaluate(const PerceptionMemory& memory, const SharedKnowledge& shared) const override;

 private:
  Tick stale_ticks_;
};

}  // namespace usar::intervention
