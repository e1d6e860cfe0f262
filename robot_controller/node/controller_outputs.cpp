#include "robot_controller/node/controller_outputs.h"

#include "common/core/log.h"
#include "robot_controller/node/controller_convert.h"

namespace usar::controller {

namespace msg = usar_msgs::msg::dds_;

namespace {

// Large samples (map snapshots, behaviour sets) are sent from Fast DDS's own
// thread so the control thread never blocks on the network for them.
template <class PubSubT>
typename dds::Writer<PubSubT>::Options async() {
  typename dds::Writer<PubSubT>::Options o;
  o.asynchronous = true;
  return o;
}

}  // namespace

// Map updates and victim candidates are durable in lockstep, candidates with a deeper history
// (the topic table, common/dds/topics.h): their readers get every one, also any sent before
// they matched.
// The batch's key names the process by its first robot (a process hosts a robot at most once).
ControllerOutputs::ControllerOutputs(dds::Participant& participant, const std::vector<std::string>& robot_ids,
                                     CandidatesStream candidates)
    : status_writer_(participant, dds::topic::kStatus, status_options()),
      map_writer_(participant, dds::topic::kMapUpdates, async<msg::MapUpdate_PubSubType>()),
      candidates_batch_("usar_controller:" + (robot_ids.empty() ? std::string() : robot_ids.front())),
      behaviours_writer_(participant, dds::topic::kBehaviours, async<msg::BehaviourSet_PubSubType>()),
      reply_writer_(participant, dds::topic::kRobotReplies) {
  PublishConfig streams;
  streams.candidates = candidates;
  if (candidates_per_robot(streams))
    candidates_writer_ = std::make_unique<CandidatesWriter>(participant, dds::topic::kVictimCandidates);
  if (candidates_batched(streams))
    candidates_batch_writer_ = std::make_unique<CandidatesBatchWriter>(participant, dds::topic::kVictimCandidatesBatch);
  if (!participant.secure()) {
    cmd_writer_ = std::make_unique<CommandWriter>(participant, dds::topic::kCmdVel);
    return;
  }
  for (const auto& id : robot_ids) {
    CommandWriter::Options o;
    o.partitions = {dds::robot_partition(id)};
    try {
      robot_cmd_writers_.emplace(id, std::make_unique<CommandWriter>(participant, dds::topic::kCmdVel, o));
    } catch (const std::runtime_error& e) {
      throw std::runtime_error("identity '" + participant.identity() + "' may not publish velocity commands for " +
                               id + " (partition " + o.partitions.front() +
                               "): make the security material with the launcher's robots per controller "
                               "(./usar security init --robots-per-controller N, docs/security.md): " + e.what());
    }
  }
}

ControllerOutputs::CommandWriter& ControllerOutputs::cmd_writer(const std::string& robot_id) {
  if (cmd_writer_) return *cmd_writer_;
  return *robot_cmd_writers_.find(robot_id)->second;  // one per hosted robot (constructor)
}

// The status writer's liveliness (MANUAL_BY_TOPIC, asserted by the loop) is
// what tells the fleet this controller is alive; if it lapses, the loop stalled.
ControllerOutputs::StatusWriter::Options ControllerOutputs::status_options() {
  StatusWriter::Options o;
  o.on_liveliness_lost = [this] { liveliness_lost_.fetch_add(1); };
  return o;
}

void ControllerOutputs::publish_behaviours(HostedRobot& r) {
  if (r.published_revision == r.core->behaviours().revision()) return;
  fill_behaviours(*r.core, r.behaviour_set);
  behaviours_writer_.write(r.behaviour_set);
  r.published_revision = r.core->behaviours().revision();
}

void ControllerOutputs::publish_map(HostedRobot& r, const SimTime& stamp) {
  OccupancyGrid* grid = r.core->map();
  if (grid == nullptr) return;
  const MapPublish what = r.schedule.map(stamp, r.ticks, *grid);
  if (what == MapPublish::kNone) return;  // keep accumulating changes
  fill_map_update(r.id, *grid, ++r.map_seq, what == MapPublish::kSnapshot, scratch_cells_, scratch_values_,
                  r.map_update);
  map_writer_.write(r.map_update);
  return_snapshot_buffers(r.map_update, scratch_cells_, scratch_values_);
  grid->clear_changes();
}

void ControllerOutputs::write_status(HostedRobot& r, const TickOutput& out, double sensor_age,
                                     std::uint32_t compute_us) {
  fill_status(*r.core, out, sensor_age, compute_us, r.status);
  r.status.map_seq(r.map_seq);
  status_writer_.write(r.status);
}

void ControllerOutputs::publish_tick(HostedRobot& r, const TickOutput& out, double sensor_age,
                                     std::uint32_t compute_us) {
  fill_command(r.id, out.tick, out.stamp, out.command, r.cmd);
  cmd_writer(r.id).write(r.cmd);
  // The map first: a status says which map update was the last by its tick (map_seq), so a
  // reader that has the status knows which update it must wait for (the trials' operator).
  publish_map(r, out.stamp);
  // At the sim's ticks that are multiples of the period, the same ticks for every robot (a
  // lockstep reader can tell which status is the last by a tick).
  if (r.schedule.status_due(out.tick, !out.stop_reason.empty())) write_status(r, out, sensor_age, compute_us);
  if (r.schedule.candidates_due(out.tick)) {
    if (candidates_batch_writer_) {
      if (candidates_batch_.holds_other_tick(out.tick)) flush();
      msg::VictimCandidates_& entry = candidates_batch_.next(out.tick);
      fill_candidates(*r.core, out.tick, entry);
      if (candidates_writer_) candidates_writer_->write(entry);
    } else {
      fill_candidates(*r.core, out.tick, r.candidates);
      candidates_writer_->write(r.candidates);
    }
  }
}

void ControllerOutputs::flush() {
  if (!candidates_batch_writer_ || candidates_batch_.empty()) return;
  candidates_batch_writer_->write(candidates_batch_.sample());
  candidates_batch_.clear();
}

void ControllerOutputs::republish(const HostedRobot& r, Tick tick) {
  cmd_writer(r.id).write(r.cmd);
  if (!r.status.robot_id().empty() && r.status.tick() == tick) status_writer_.write(r.status);
}

void ControllerOutputs::publish_stop(HostedRobot& r, const TickOutput& stop, double age) {
  fill_command(r.id, r.last_tick, r.last_stamp, stop.command, r.cmd);
  cmd_writer(r.id).write(r.cmd);
  write_status(r, stop, age, 0);
}

void ControllerOutputs::send_reply(const std::string& command_id, const std::string& operator_id, const char* kind,
                                   const std::string& robot_id, const CommandResult& result, SimTime stamp) {
  fill_reply(command_id, operator_id, kind, robot_id, result, stamp, reply_);
  reply_writer_.write(reply_);
  if (!result.accepted)
    log::info("controller") << robot_id << ": " << kind << " command '" << command_id << "' refused: " << result.reason;
}

}  // namespace usar::controller
