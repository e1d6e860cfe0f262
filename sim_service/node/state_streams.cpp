#include "sim_service/node/state_streams.h"

namespace usar::sim {

namespace msg = usar_msgs::msg::dds_;

StateStreams::StateStreams(dds::Participant& p, bool batched) : per_robot_(p, dds::topic::kSimRobotState) {
  if (batched) batch_writer_ = std::make_unique<dds::Writer<msg::SimRobotStates_PubSubType>>(p, dds::topic::kSimRobotStates);
}

void StateStreams::begin(Tick tick) { batch_.begin(tick); }

void StateStreams::write(const StateRoute& route, const std::string& robot_id, Tick tick, SimTime now,
                         const ActuatorState& a) {
  if (route.per_robot) {
    fill_state(robot_id, tick, now, a, msg_);
    per_robot_.write(msg_);
  }
  if (route.batch && batch_writer_) batch_.add(robot_id, tick, now, a);
}

void StateStreams::flush() {
  if (batch_writer_ && !batch_.empty()) batch_writer_->write(batch_.sample());
}

void StateStreams::wait_for_acknowledgments(const eprosima::fastrtps::Duration_t& grace) {
  per_robot_.native()->wait_for_acknowledgments(grace);
  if (batch_writer_) batch_writer_->native()->wait_for_acknowledgments(grace);
}

}  // namespace usar::sim
