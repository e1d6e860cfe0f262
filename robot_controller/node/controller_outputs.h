#pragma once

#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <atomic>
#include <cstdint>
#include <functional>
#include <map>
#include <memory>
#include <string>
#include <vector>

#include "common/dds/candidates_batch.h"
#include "common/dds/endpoint.h"
#include "robot_controller/core/controller.h"
#include "robot_controller/node/hosted_robot.h"

namespace usar::controller {

/// The controller node's writers, one per output topic (keyed by robot), and what a tick, a
/// stop or a command reply writes. Called from the control thread only.
/// In the secure profile velocity commands have one writer per hosted robot, in that robot's
/// partition (dds::robot_partition), which only this process's identity may write to
/// (docs/security.md, "A controller only for its own robots").
/// Victim candidates go per robot, in one batch per tick for all hosted robots, or both
/// (controller.publish.candidates): a batch is written when a list of another tick comes, and
/// at flush(), which the node calls once it has answered the frames it took.
class ControllerOutputs {
 public:
  /// Throws std::runtime_error naming the robot and the identity if the identity's grant does
  /// not allow a hosted robot's partition (secure profile).
  ControllerOutputs(dds::Participant& participant, const std::vector<std::string>& robot_ids,
                    CandidatesStream candidates);

  /// The robot's behaviour set, when its revision changed since it was last published.
  void publish_behaviours(HostedRobot& r);
  /// A tick's command, and its map update, status and candidates when r.schedule says so.
  void publish_tick(HostedRobot& r, const TickOutput& out, double sensor_age, std::uint32_t compute_us);
  /// A repeated frame for the tick answered last: the same command again, and the same status if
  /// that tick had one (a reader that matched late needs it to take the tick in order).
  void republish(const HostedRobot& r, Tick tick);
  /// A stale robot's stop (`age`: sim seconds since its last frame): a zero command and a status.
  void publish_stop(HostedRobot& r, const TickOutput& stop, double age);
  /// A frame of tick `tick` is about to be answered: writes the candidates' batch if it holds
  /// another tick's lists (a batch holds one tick; a reader may be waiting for those).
  void begin_tick(Tick tick) {
    if (candidates_batch_.holds_other_tick(tick)) flush();
  }
  /// Writes the candidates' batch of the frames answered so far, if it holds any.
  void flush();
  /// The reply to an operator command (`kind`: "joystick", ...); a refusal is logged.
  void send_reply(const std::string& command_id, const std::string& operator_id, const char* kind,
                  const std::string& robot_id, const CommandResult& result, SimTime stamp);

  /// Asserts the status writer's liveliness (MANUAL_BY_TOPIC): the fleet's sign this loop is alive.
  void assert_liveliness() { status_writer_.assert_liveliness(); }
  /// How often that liveliness lapsed (counted by the writer's listener).
  std::uint64_t liveliness_lost() const { return liveliness_lost_.load(); }

 private:
  void publish_map(HostedRobot& r, const SimTime& stamp);
  void write_status(HostedRobot& r, const TickOutput& out, double sensor_age, std::uint32_t compute_us);

  using StatusWriter = dds::Writer<usar_msgs::msg::dds_::RobotStatus_PubSubType>;
  using CommandWriter = dds::Writer<usar_msgs::msg::dds_::VelocityCommand_PubSubType>;
  StatusWriter::Options status_options();
  /// The writer of robot `robot_id`'s velocity commands (a hosted robot).
  CommandWriter& cmd_writer(const std::string& robot_id);

  std::atomic<std::uint64_t> liveliness_lost_{0};
  std::unique_ptr<CommandWriter> cmd_writer_;  ///< default profile: every hosted robot's commands
  std::map<std::string, std::unique_ptr<CommandWriter>, std::less<>> robot_cmd_writers_;  ///< secure profile
  StatusWriter status_writer_;
  dds::Writer<usar_msgs::msg::dds_::MapUpdate_PubSubType> map_writer_;
  using CandidatesWriter = dds::Writer<usar_msgs::msg::dds_::VictimCandidates_PubSubType>;
  using CandidatesBatchWriter = dds::Writer<usar_msgs::msg::dds_::VictimCandidatesBatch_PubSubType>;
  std::unique_ptr<CandidatesWriter> candidates_writer_;          ///< per robot (per_robot, both)
  std::unique_ptr<CandidatesBatchWriter> candidates_batch_writer_;  ///< batch, both
  dds::CandidatesBatch candidates_batch_;
  dds::Writer<usar_msgs::msg::dds_::BehaviourSet_PubSubType> behaviours_writer_;
  dds::Writer<usar_msgs::msg::dds_::CommandReply_PubSubType> reply_writer_;
  // Reused buffers (the steady state allocates nothing of its own).
  usar_msgs::msg::dds_::CommandReply_ reply_;
  std::vector<std::uint32_t> scratch_cells_;
  std::vector<std::int8_t> scratch_values_;
};

}  // namespace usar::controller
