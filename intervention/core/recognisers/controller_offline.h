#pragma once

#include "intervention/core/recogniser.h"

namespace usar::intervention {

/// controller offline: the robot's controller cannot be relied on.
/// Any of:
///  - its status writer lost DDS liveliness (MANUAL_BY_TOPIC, detected by DDS
///    within the state role's lease, qos.state.lease_s: a killed, frozen or
///    disconnected controller);
///  - it stopped answering the clock: its newest status or command answers a
///    tick more than `max_tick_lag` ticks behind the simulation's (real-time
///    clock only: in lockstep the simulation waits for every controller, so a
///    lag seen here is this service's backlog);
///  - no controller ever reported for a robot the simulation has had for
///    `startup_grace_s`.
class ControllerOfflineRecogniser final : public Recogniser {
 public:
  static RecogniserTypeInfo type_info();
  explicit ControllerOfflineRecogniser(const ParamSet& p);

  Verdict evaluate(const PerceptionMemory& memory, const SharedKnowledge& shared) const override;

 private:
  Tick max_tick_lag_;
  SimTime startup_grace_;
};

}  // namespace usar::intervention
