#pragma once

#include <array>
#include <cstddef>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <vector>

#include "common/core/perception.h"
#include "common/core/sim_time.h"
#include "sim_service/core/loop_probe.h"
#include "sim_service/core/partition_guard.h"

namespace usar::sim {

/// The DDS instance a command came in (InstanceHandle_t's 16 bytes, converted at the edge):
/// deadline lapses are reported by instance, and the intake maps it to the robot.
using InstanceKey = std::array<std::uint8_t, 16>;

/// One velocity command as the intake takes it, converted from the DDS sample once.
struct IncomingCommand {
  int robot = -1;  ///< the named robot's index, -1 for an id the world does not have
  Velocity v;
  Tick tick = 0;  ///< the tick it answers (VelocityCommand_.tick)
  /// Secure profile: the robot whose partition the sample came through; nothing otherwise.
  std::optional<std::size_t> partition_robot;
  InstanceKey instance{};
  LoopProbe::TimePoint read_at{};  ///< when the sim read it (the loop probe's t1)
};

/// A command accepted for the loop: applied at the next drain, in arrival order.
struct PendingCommand {
  int robot;
  Velocity v;
  Tick tick;
};

/// What the intake did with a command.
enum class IntakeVerdict {
  kAccepted,              ///< queued for the loop
  kRefusedPartitionFirst, ///< secure profile: names another robot than its partition's; the first from that partition (log it)
  kRefusedPartition,      ///< the same, again from that partition (counted, not logged)
  kUnknownRobot,          ///< names a robot the world does not have (default profile)
};

/// The verdict, and whether the command answered a frame the loop probe kept (its first answer).
struct IntakeResult {
  IntakeVerdict verdict;
  bool probe_paired = false;
};

/// The sim's command intake (docs/architecture.md): every velocity command read from DDS passes
/// here once. It applies the secure profile's partition check (PartitionGuard), drops commands
/// for unknown robots (counted), keeps the loop probe's answers, remembers which DDS instance
/// carries each robot's commands (for deadline lapses) and queues the accepted commands for
/// the loop, which takes them between ticks. Plain data, one owner: the caller serialises every
/// call (commands and lapses arrive on Fast DDS's threads, the loop takes them on its own).
/// No call throws; receive() allocates only beyond the inbox's reserve and once per robot.
class CommandIntake {
 public:
  /// `robots` robots (indices 0..robots-1); `loop_probe`: keep the loop probe's samples.
  CommandIntake(std::size_t robots, bool loop_probe);

  /// Judges one command and queues it if accepted.
  IntakeResult receive(const IncomingCommand& c);

  /// The commands of robot `instance` missed their DDS deadline: a note for the loop, true;
  /// false (nothing lapsed) for an instance that never carried an accepted command.
  bool deadline_missed(const InstanceKey& instance);

  /// The sim wrote robot `robot`'s frame of tick `tick` at `at` (the loop probe; nothing without).
  void frame_written(std::size_t robot, Tick tick, LoopProbe::TimePoint at);

  /// The commands queued since the last take, in arrival order (the lockstep barrier reads them).
  const std::vector<PendingCommand>& pending() const { return inbox_; }
  bool has_deadline_notes() const { return !deadline_notes_.empty(); }

  /// Moves the queued commands into `commands` (cleared first; its buffer becomes the next
  /// inbox, so steady state does not allocate).
  void take_commands(std::vector<PendingCommand>& commands);
  /// Moves the robots whose commands lapsed (one entry a lapse) into `robots` (cleared first).
  void take_deadline_notes(std::vector<int>& robots);

  std::uint64_t accepted_total() const { return accepted_; }
  /// Commands refused for naming another robot than their partition's (secure profile).
  std::uint64_t refused_partition_total() const { return guard_.refused_total(); }
  std::uint64_t unknown_robot_total() const { return unknown_; }

  /// The loop probe, or null without one.
  const LoopProbe* loop_probe() const { return probe_.get(); }

 private:
  std::size_t robots_;
  PartitionGuard guard_;
  std::unique_ptr<LoopProbe> probe_;
  std::vector<PendingCommand> inbox_;
  std::vector<int> deadline_notes_;
  std::vector<bool> instance_known_;
  std::map<InstanceKey, int> robot_of_instance_;
  std::uint64_t accepted_ = 0;
  std::uint64_t unknown_ = 0;
};

}  // namespace usar::sim
