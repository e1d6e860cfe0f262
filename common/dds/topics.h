#pragma once

#include <cstdint>
#include <string>
#include <string_view>

#include "common/core/dds_config.h"

namespace usar::dds {

// Every DDS topic of the system, in one table: its name, wire type, QoS role and, for the
// lockstep streams, what they need in lockstep at both ends (LockstepQos).
// Participant::topic() refuses any name not listed here, and tests/docs check
// that docs/topics.md documents exactly this table, so code, QoS and docs agree.
//
// Names follow ROS 2's mapping ("rt/" + ROS topic name). The internal data plane
// uses keyed topics (one topic, one instance per robot); ROS 2-standard per-robot
// streams ("rt/<robot>/scan", ...) are offered when a profile sets ros2.enabled.
// "{robot}" in a name stands for a robot id.

/// What a stream needs in lockstep (the participant's clock: Participant::lockstep()) beyond its
/// role, at both ends: dds::Writer and dds::Reader apply it to every writer and reader of the
/// topic alike, so the two ends cannot disagree (a transient-local reader against a volatile
/// writer never matches). docs/topics.md's "lockstep" column says the same for each topic.
struct LockstepQos {
  /// Transient-local: a reader that matched a moment after the first samples went out (start-up)
  /// still gets them from the writer's history.
  bool durable = false;
  /// Keep at least this many samples per instance (0 = the role's): none is overwritten before it
  /// is taken, or before a late reader got it.
  int history = 0;
  constexpr bool any() const { return durable || history > 0; }
};

struct TopicInfo {
  std::string_view name;
  std::string_view type;
  Role role;
  LockstepQos lockstep = {};
};

/// Lockstep streams: what each needs, and why.
namespace lockstep_qos {
/// Ground truth: the sim starts once its writer matched the recorder (sim.clock.lockstep_truth_readers),
/// but the recorder's reader may match a moment later; every tick from the first comes from the
/// history (qos.state.history per robot), so the first row (coverage at 0 s) is the same in every run.
/// Keep-last depth per robot: the recorder is outside the barrier, so under load its listener
/// falls behind the sim; with the trial layer's 100 a robot whose samples came 50 ticks behind
/// the others made WholeTicks take 50 ticks incomplete (truth_ticks_incomplete=50, seen once at
/// load ~40). The recorder's WholeTicks waits as long as this depth keeps a sample (kTruthLagTicks).
inline constexpr LockstepQos kTruth{true, 2000};
/// Map updates: the simulated operator waits for every update a status names (RobotStatus_.map_seq),
/// also those sent before its reader matched.
inline constexpr LockstepQos kMapUpdates{true, 0};
/// Victim candidates: the bridge builds the registry from every batch in tick order, and the
/// intervention service's TickSequencer waits for every robot's batch of a candidates tick, so
/// none may be lost: a reader that matched moments after a batch was sent is repaired from the
/// history, and a repaired burst is not overwritten before it is taken.
inline constexpr LockstepQos kCandidates{true, 32};
/// The same candidates batched per controller process (controller.publish.candidates): one
/// instance per process, and a process writes a tick's batch in as many samples as drains of its
/// frames it took (one when all its robots' frames came at once, at most one per robot), so 128
/// batches keep at least 32 candidate ticks of a 4-robot process, and 42 of the trials' 3-robot one.
inline constexpr LockstepQos kCandidatesBatch{true, 128};
/// The victim registry: every version of a record, not only the newest (the controllers and the
/// intervention service apply each at its own tick, the trials score each row from the versions
/// decided by its tick): keeping only the last would make what they knew in between depend on
/// when a thread took them.
inline constexpr LockstepQos kRegistry{true, 64};
/// The operator's interaction counts: the trials score each row from every version counted by its
/// tick, the first row (0 s) from the commands of tick 0. Those are answered while the system still
/// waits at tick 0, when the runner's reader may not have matched the bridge's writer yet (under
/// DDS Security its handshake with the bridge can end after them): a volatile writer dropped them
/// and that row counted 0 interactions instead of 1 (security_trials_test, 1 run in ~20). Every
/// version, from the history. The runner is outside the barrier: with 64 kept, a runner whose
/// listener fell 64 replies behind under load lost versions, and a row then counted an older one
/// (rows differed, the header's counts did not: c20_w1 teleoperated). One version per reply, so
/// this depth is more than any trial answers (a 30-min trial: about 1,000 commands).
inline constexpr LockstepQos kInteractions{true, 20000};
/// How far (ticks) one robot's ground truth may lag the others' before a reader takes a tick
/// without it: as deep as the writer's history keeps it, so only a lost sample makes a tick
/// incomplete, never a late one.
inline constexpr std::uint64_t kTruthLagTicks = static_cast<std::uint64_t>(kTruth.history);
}  // namespace lockstep_qos

/// The QoS role an endpoint of topic `t` gets: `role` (the table's, or a replacement), with what
/// the stream needs in lockstep (t.lockstep) when `lockstep`. The one rule writers and readers share.
QosRole endpoint_role(const TopicInfo& t, QosRole role, bool lockstep);

/// docs/topics.md's "lockstep" column for `q`: "-", "durable", "keep last 64", "durable, keep last 32".
std::string describe(const LockstepQos& q);

namespace topic {
// Simulation
inline constexpr std::string_view kClock = "rt/usar/clock";
inline constexpr std::string_view kWorldInfo = "rt/usar/world";
inline constexpr std::string_view kSensors = "rt/usar/sensors";
inline constexpr std::string_view kCmdVel = "rt/usar/cmd_vel";
inline constexpr std::string_view kSimRobotState = "rt/usar/sim_robot_state";
/// The same states, one sample per tick for the whole fleet (sim.publish.robot_states).
inline constexpr std::string_view kSimRobotStates = "rt/usar/sim_robot_states";
inline constexpr std::string_view kLockstepReady = "rt/usar/lockstep/ready";
// Ground truth: metrics, trials and rendering only (tests/architecture enforces who may read it)
inline constexpr std::string_view kTruthWorld = "rt/usar/truth/world";
inline constexpr std::string_view kTruthRobots = "rt/usar/truth/robots";
// Controllers
inline constexpr std::string_view kStatus = "rt/usar/status";
/// The launcher's state of every process it supervises (restarting, down, ...).
inline constexpr std::string_view kServiceStates = "rt/usar/launch/services";
inline constexpr std::string_view kMapUpdates = "rt/usar/map_updates";
inline constexpr std::string_view kVictimCandidates = "rt/usar/victim_candidates";
/// The same candidates, one sample per controller process per tick (controller.publish.candidates).
inline constexpr std::string_view kVictimCandidatesBatch = "rt/usar/victim_candidates/batch";
inline constexpr std::string_view kBehaviours = "rt/usar/behaviours";
// Intervention
inline constexpr std::string_view kAlerts = "rt/usar/alerts";
inline constexpr std::string_view kAlertProgress = "rt/usar/alerts/progress";
inline constexpr std::string_view kAttention = "rt/usar/attention";
inline constexpr std::string_view kInterventionCommands = "rt/usar/intervention/commands";
inline constexpr std::string_view kInterventionReplies = "rt/usar/intervention/replies";
// HMI bridge (aggregation)
inline constexpr std::string_view kFleet = "rt/usar/fleet";
inline constexpr std::string_view kMergedMap = "rt/usar/merged_map";
inline constexpr std::string_view kSearchedArea = "rt/usar/searched_area";
inline constexpr std::string_view kVictimRegistry = "rt/usar/victim_registry";
inline constexpr std::string_view kRegistryProgress = "rt/usar/victim_registry/progress";
inline constexpr std::string_view kInteractions = "rt/usar/interactions";
// Operator API (any DDS client publishes; the bridge validates and replies)
inline constexpr std::string_view kOpSelect = "rt/usar/operator/select";
inline constexpr std::string_view kOpJoystick = "rt/usar/operator/joystick";
inline constexpr std::string_view kOpWaypoints = "rt/usar/operator/waypoints";
inline constexpr std::string_view kOpBehaviour = "rt/usar/operator/behaviour";
inline constexpr std::string_view kOpMode = "rt/usar/operator/mode";
inline constexpr std::string_view kOpEstop = "rt/usar/operator/estop";
inline constexpr std::string_view kOpLabel = "rt/usar/operator/label";
inline constexpr std::string_view kOpAlert = "rt/usar/operator/alert";
inline constexpr std::string_view kOpReplies = "rt/usar/operator/replies";
// Validated commands, bridge -> controller, and the controllers' answers
inline constexpr std::string_view kRobotJoystick = "rt/usar/robot/joystick";
inline constexpr std::string_view kRobotWaypoints = "rt/usar/robot/waypoints";
inline constexpr std::string_view kRobotBehaviour = "rt/usar/robot/behaviour";
inline constexpr std::string_view kRobotMode = "rt/usar/robot/mode";
inline constexpr std::string_view kRobotEstop = "rt/usar/robot/estop";
inline constexpr std::string_view kRobotReplies = "rt/usar/robot/replies";
// Trials
inline constexpr std::string_view kTrialMetrics = "rt/usar/trial_metrics";
// ROS 2 standard streams (profile: ros2.enabled)
inline constexpr std::string_view kRosClock = "rt/clock";
inline constexpr std::string_view kRosTf = "rt/tf";
inline constexpr std::string_view kRosMap = "rt/map";
inline constexpr std::string_view kRosGoalPose = "rt/goal_pose";
inline constexpr std::string_view kRosScan = "rt/{robot}/scan";
inline constexpr std::string_view kRosOdom = "rt/{robot}/odom";
inline constexpr std::string_view kRosCmdVel = "rt/{robot}/cmd_vel";
}  // namespace topic

namespace type {
inline constexpr std::string_view kSimClock = "usar_msgs::msg::dds_::SimClock_";
inline constexpr std::string_view kWorldInfo = "usar_msgs::msg::dds_::WorldInfo_";
inline constexpr std::string_view kWorldDescription = "usar_msgs::msg::dds_::WorldDescription_";
inline constexpr std::string_view kGroundTruthRobot = "usar_msgs::msg::dds_::GroundTruthRobot_";
inline constexpr std::string_view kSensorFrame = "usar_msgs::msg::dds_::SensorFrame_";
inline constexpr std::string_view kVelocityCommand = "usar_msgs::msg::dds_::VelocityCommand_";
inline constexpr std::string_view kSimRobotState = "usar_msgs::msg::dds_::SimRobotState_";
inline constexpr std::string_view kSimRobotStates = "usar_msgs::msg::dds_::SimRobotStates_";
inline constexpr std::string_view kLockstepReady = "usar_msgs::msg::dds_::LockstepReady_";
inline constexpr std::string_view kRobotStatus = "usar_msgs::msg::dds_::RobotStatus_";
inline constexpr std::string_view kMapUpdate = "usar_msgs::msg::dds_::MapUpdate_";
inline constexpr std::string_view kVictimCandidates = "usar_msgs::msg::dds_::VictimCandidates_";
inline constexpr std::string_view kVictimCandidatesBatch = "usar_msgs::msg::dds_::VictimCandidatesBatch_";
inline constexpr std::string_view kBehaviourSet = "usar_msgs::msg::dds_::BehaviourSet_";
inline constexpr std::string_view kAlert = "usar_msgs::msg::dds_::Alert_";
inline constexpr std::string_view kAlertProgress = "usar_msgs::msg::dds_::AlertProgress_";
inline constexpr std::string_view kAttentionState = "usar_msgs::msg::dds_::AttentionState_";
inline constexpr std::string_view kServiceState = "usar_msgs::msg::dds_::ServiceState_";
inline constexpr std::string_view kFleetState = "usar_msgs::msg::dds_::FleetState_";
inline constexpr std::string_view kVictimRecord = "usar_msgs::msg::dds_::VictimRecord_";
inline constexpr std::string_view kRegistryProgress = "usar_msgs::msg::dds_::RegistryProgress_";
inline constexpr std::string_view kInteractionCounts = "usar_msgs::msg::dds_::InteractionCounts_";
inline constexpr std::string_view kSelectRobot = "usar_msgs::msg::dds_::SelectRobot_";
inline constexpr std::string_view kJoystickCommand = "usar_msgs::msg::dds_::JoystickCommand_";
inline constexpr std::string_view kWaypointCommand = "usar_msgs::msg::dds_::WaypointCommand_";
inline constexpr std::string_view kBehaviourCommand = "usar_msgs::msg::dds_::BehaviourCommand_";
inline constexpr std::string_view kModeCommand = "usar_msgs::msg::dds_::ModeCommand_";
inline constexpr std::string_view kEmergencyStop = "usar_msgs::msg::dds_::EmergencyStop_";
inline constexpr std::string_view kVictimLabelCommand = "usar_msgs::msg::dds_::VictimLabelCommand_";
inline constexpr std::string_view kAlertCommand = "usar_msgs::msg::dds_::AlertCommand_";
inline constexpr std::string_view kCommandReply = "usar_msgs::msg::dds_::CommandReply_";
inline constexpr std::string_view kTrialMetrics = "usar_msgs::msg::dds_::TrialMetrics_";
inline constexpr std::string_view kRosClock = "rosgraph_msgs::msg::dds_::Clock_";
inline constexpr std::string_view kRosTf = "tf2_msgs::msg::dds_::TFMessage_";
inline constexpr std::string_view kRosOccupancyGrid = "nav_msgs::msg::dds_::OccupancyGrid_";
inline constexpr std::string_view kRosPoseStamped = "geometry_msgs::msg::dds_::PoseStamped_";
inline constexpr std::string_view kRosLaserScan = "sensor_msgs::msg::dds_::LaserScan_";
inline constexpr std::string_view kRosOdometry = "nav_msgs::msg::dds_::Odometry_";
inline constexpr std::string_view kRosTwist = "geometry_msgs::msg::dds_::Twist_";
}  // namespace type

inline constexpr TopicInfo kTopics[] = {
    {topic::kClock, type::kSimClock, Role::kClock},
    {topic::kWorldInfo, type::kWorldInfo, Role::kConfig},
    {topic::kSensors, type::kSensorFrame, Role::kSensor},
    {topic::kCmdVel, type::kVelocityCommand, Role::kCommand},
    {topic::kSimRobotState, type::kSimRobotState, Role::kState},
    {topic::kSimRobotStates, type::kSimRobotStates, Role::kState},
    {topic::kLockstepReady, type::kLockstepReady, Role::kConfig},
    {topic::kTruthWorld, type::kWorldDescription, Role::kConfig},
    {topic::kTruthRobots, type::kGroundTruthRobot, Role::kState, lockstep_qos::kTruth},
    {topic::kStatus, type::kRobotStatus, Role::kState},
    {topic::kMapUpdates, type::kMapUpdate, Role::kMap, lockstep_qos::kMapUpdates},
    {topic::kVictimCandidates, type::kVictimCandidates, Role::kState, lockstep_qos::kCandidates},
    {topic::kVictimCandidatesBatch, type::kVictimCandidatesBatch, Role::kState, lockstep_qos::kCandidatesBatch},
    {topic::kBehaviours, type::kBehaviourSet, Role::kConfig},
    {topic::kAlerts, type::kAlert, Role::kAlert},
    {topic::kAlertProgress, type::kAlertProgress, Role::kConfig},
    {topic::kAttention, type::kAttentionState, Role::kConfig},
    {topic::kInterventionCommands, type::kAlertCommand, Role::kOperator},
    {topic::kInterventionReplies, type::kCommandReply, Role::kReply},
    {topic::kFleet, type::kFleetState, Role::kState},
    {topic::kMergedMap, type::kMapUpdate, Role::kMap},
    {topic::kSearchedArea, type::kMapUpdate, Role::kMap},
    {topic::kVictimRegistry, type::kVictimRecord, Role::kConfig, lockstep_qos::kRegistry},
    {topic::kRegistryProgress, type::kRegistryProgress, Role::kConfig},
    {topic::kInteractions, type::kInteractionCounts, Role::kState, lockstep_qos::kInteractions},
    {topic::kServiceStates, type::kServiceState, Role::kConfig},
    {topic::kOpSelect, type::kSelectRobot, Role::kOperator},
    {topic::kOpJoystick, type::kJoystickCommand, Role::kOperator},
    {topic::kOpWaypoints, type::kWaypointCommand, Role::kOperator},
    {topic::kOpBehaviour, type::kBehaviourCommand, Role::kOperator},
    {topic::kOpMode, type::kModeCommand, Role::kOperator},
    {topic::kOpEstop, type::kEmergencyStop, Role::kOperator},
    {topic::kOpLabel, type::kVictimLabelCommand, Role::kOperator},
    {topic::kOpAlert, type::kAlertCommand, Role::kOperator},
    {topic::kOpReplies, type::kCommandReply, Role::kReply},
    {topic::kRobotJoystick, type::kJoystickCommand, Role::kOperator},
    {topic::kRobotWaypoints, type::kWaypointCommand, Role::kOperator},
    {topic::kRobotBehaviour, type::kBehaviourCommand, Role::kOperator},
    {topic::kRobotMode, type::kModeCommand, Role::kOperator},
    {topic::kRobotEstop, type::kEmergencyStop, Role::kOperator},
    {topic::kRobotReplies, type::kCommandReply, Role::kReply},
    {topic::kTrialMetrics, type::kTrialMetrics, Role::kState},
    {topic::kRosClock, type::kRosClock, Role::kRosOut},
    {topic::kRosTf, type::kRosTf, Role::kRosOut},
    {topic::kRosMap, type::kRosOccupancyGrid, Role::kConfig},
    {topic::kRosGoalPose, type::kRosPoseStamped, Role::kRosIn},
    {topic::kRosScan, type::kRosLaserScan, Role::kRosOut},
    {topic::kRosOdom, type::kRosOdometry, Role::kRosOut},
    {topic::kRosCmdVel, type::kRosTwist, Role::kRosIn},
};

/// The table entry whose name matches `name` ("{robot}" matches one path
/// segment of letters, digits and '_'), or nullptr.
const TopicInfo* find_topic(std::string_view name);

/// Expands "{robot}" in a pattern: per_robot(topic::kRosScan, "robot_1") == "rt/robot_1/scan".
std::string per_robot(std::string_view pattern, std::string_view robot_id);

/// Secure profile (docs/security.md, "A controller only for its own robots"): the partition
/// that carries robot `robot_id`'s velocity commands, "robot/<robot_id>", which a controller's
/// grant names for each robot it hosts. Throws std::runtime_error for an id that is empty or
/// holds anything but letters, digits, '_', '.', '-' (a '*' would be a partition pattern).
std::string robot_partition(std::string_view robot_id);
/// The pattern matching every robot's partition: what readers of all robots' commands use.
inline constexpr std::string_view kAnyRobotPartition = "robot/*";

}  // namespace usar::dds
