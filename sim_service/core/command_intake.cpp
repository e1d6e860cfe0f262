#include "sim_service/core/command_intake.h"

namespace usar::sim {

CommandIntake::CommandIntake(std::size_t robots, bool loop_probe)
    : robots_(robots),
      guard_(robots),
      probe_(loop_probe ? std::make_unique<LoopProbe>(robots) : nullptr),
      instance_known_(robots, false) {
  inbox_.reserve(1024);
}

IntakeResult CommandIntake::receive(const IncomingCommand& c) {
  if (c.partition_robot) {
    switch (guard_.check(*c.partition_robot, c.robot)) {
      case PartitionGuard::Verdict::kAccept:
        break;
      case PartitionGuard::Verdict::kRefuseFirst:
        return {IntakeVerdict::kRefusedPartitionFirst};
      case PartitionGuard::Verdict::kRefuse:
        return {IntakeVerdict::kRefusedPartition};
    }
  }
  if (c.robot < 0 || static_cast<std::size_t>(c.robot) >= robots_) {
    ++unknown_;
    return {IntakeVerdict::kUnknownRobot};
  }
  const auto r = static_cast<std::size_t>(c.robot);
  inbox_.push_back({c.robot, c.v, c.tick});
  ++accepted_;
  IntakeResult out{IntakeVerdict::kAccepted};
  if (probe_) out.probe_paired = probe_->command_read(r, c.tick, c.read_at);
  if (!instance_known_[r]) {
    instance_known_[r] = true;
    robot_of_instance_[c.instance] = c.robot;
  }
  return out;
}

bool CommandIntake::deadline_missed(const InstanceKey& instance) {
  const auto it = robot_of_instance_.find(instance);
  if (it == robot_of_instance_.end()) return false;  // a robot that never sent a command: nothing lapsed
  deadline_notes_.push_back(it->second);
  return true;
}

void CommandIntake::frame_written(std::size_t robot, Tick tick, LoopProbe::TimePoint at) {
  if (probe_) probe_->frame_written(robot, tick, at);
}

void CommandIntake::take_commands(std::vector<PendingCommand>& commands) {
  commands.clear();
  commands.swap(inbox_);
  if (inbox_.capacity() < commands.capacity()) inbox_.reserve(commands.capacity());
}

void CommandIntake::take_deadline_notes(std::vector<int>& robots) {
  robots.clear();
  robots.swap(deadline_notes_);
}

}  // namespace usar::sim
