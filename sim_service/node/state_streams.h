#pragma once

#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <memory>
#include <string>

#include "common/dds/endpoint.h"
#include "sim_service/core/tick_output.h"
#include "sim_service/node/sim_convert.h"

namespace usar::sim {

/// The sim's actuator-state writers: rt/usar/sim_robot_state, and rt/usar/sim_robot_states
/// when states are batched. It writes where TickOutput routes each state; it decides nothing.
class StateStreams {
 public:
  /// The per-robot writer on `p`, and the batch writer if `batched`.
  StateStreams(dds::Participant& p, bool batched);

  /// Starts tick `tick`'s batch (empty).
  void begin(Tick tick);
  /// Robot `robot_id`'s state `a` at `tick` / `now`: written on its own at once if
  /// `route.per_robot`, added to the tick's batch if `route.batch`.
  void write(const StateRoute& route, const std::string& robot_id, Tick tick, SimTime now, const ActuatorState& a);
  /// Writes the tick's batch if anything was added to it.
  void flush();
  /// Waits up to `grace` for every matched reader to acknowledge what was written.
  void wait_for_acknowledgments(const eprosima::fastrtps::Duration_t& grace);

 private:
  dds::Writer<usar_msgs::msg::dds_::SimRobotState_PubSubType> per_robot_;
  std::unique_ptr<dds::Writer<usar_msgs::msg::dds_::SimRobotStates_PubSubType>> batch_writer_;
  usar_msgs::msg::dds_::SimRobotState_ msg_;
  StateBatch batch_{"usar_sim"};
};

}  // namespace usar::sim
