#include "sim_service/core/tick_output.h"

namespace usar::sim {

TickOutput::TickOutput(const SimConfig& c, std::size_t robots)
    : streams_{states_per_robot(c), states_batched(c)}, rate_(c.publish, robots) {}

StateRoute TickOutput::state(std::size_t robot, Tick t, const ActuatorState& a) {
  return rate_.state_due(robot, t, a) ? streams_ : StateRoute{};
}

}  // namespace usar::sim
