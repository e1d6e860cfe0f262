#include "hmi_bridge/node/bridge_inputs.h"

#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/geometry_msgsPubSubTypes.h>
#include <usar_idl/launchPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <exception>
#include <map>
#include <string>

#include "common/dds/candidates_batch.h"
#include "common/dds/cdr.h"
#include "common/dds/convert.h"
#include "common/dds/perception_convert.h"
#include "hmi_bridge/convert/bridge_convert.h"
#include "hmi_bridge/core/foxglove/viz.h"

namespace usar::bridge {
namespace {

/// Decodes a sample kept as its bytes (dds::CdrOnly); false if they are not one.
template <class PubSubT>
bool decode(const std::string& cdr, typename PubSubT::type& out) {
  try {
    return dds::from_cdr<PubSubT>(cdr, out);
  } catch (const std::exception&) {
    return false;  // fastcdr throws on truncated input
  }
}

}  // namespace

BridgeInputs::BridgeInputs(const Profile& profile, dds::Participant& participant, Targets targets)
    : profile_(profile), participant_(participant), t_(targets) {
  subscribe_commands();
  subscribe_world();
  subscribe_console_only();
  subscribe_knowledge();
  subscribe_victims_and_maps();
  if (profile.ros2.enabled) subscribe_ros2();
}

void BridgeInputs::subscribe_commands() {
  // Only the rate limit on this (Fast DDS's) thread, then the conversion of what it did not refuse
  // silently; the command thread decides (CommandPath).
  auto on_command = [this](const auto& m) {
    t_.commands.offer(m.operator_id(), [&]() -> std::variant<OperatorCommand, MalformedCommand> {
      Converted c = from_msg(m);
      if (auto* why = std::get_if<std::string>(&c))
        return MalformedCommand{header_of(m), *why};  // e.g. an out-of-range enum: still exactly one reply
      return std::get<OperatorCommand>(std::move(c));
    });
  };
  reader<msg::SelectRobot_PubSubType>(dds::topic::kOpSelect, on_command);
  reader<msg::JoystickCommand_PubSubType>(dds::topic::kOpJoystick, on_command);
  reader<msg::WaypointCommand_PubSubType>(dds::topic::kOpWaypoints, on_command);
  reader<msg::BehaviourCommand_PubSubType>(dds::topic::kOpBehaviour, on_command);
  reader<msg::ModeCommand_PubSubType>(dds::topic::kOpMode, on_command);
  reader<msg::EmergencyStop_PubSubType>(dds::topic::kOpEstop, on_command);
  reader<msg::VictimLabelCommand_PubSubType>(dds::topic::kOpLabel, on_command);
  reader<msg::AlertCommand_PubSubType>(dds::topic::kOpAlert, on_command);
  auto on_verdict = [this](const msg::CommandReply_& m) { t_.commands.verdict(from_msg(m)); };
  reader<msg::CommandReply_PubSubType>(dds::topic::kRobotReplies, on_verdict);
  reader<msg::CommandReply_PubSubType>(dds::topic::kInterventionReplies, on_verdict);
}

void BridgeInputs::subscribe_world() {
  raw_reader<msg::SimClock_PubSubType>(dds::topic::kClock, [this](const dds::WithCdr<msg::SimClock_>& m) {
    t_.clock.set(dds::from_msg(m.stamp()), m.tick());
    t_.console.forward_raw(kChClock, m.cdr, true);
  });
  raw_reader<msg::WorldInfo_PubSubType>(dds::topic::kWorldInfo, [this](const dds::WithCdr<msg::WorldInfo_>& m) {
    std::vector<std::string> robots;
    for (const auto& r : m.robots()) robots.push_back(r.robot_id());
    t_.commands.set_world(m.width(), m.height(), robots);
    t_.maps.set_arena(m.width(), m.height());
    t_.console.forward_raw(kChWorld, m.cdr, false, "world");
  });
  raw_reader<msg::RobotStatus_PubSubType>(dds::topic::kStatus, [this](const dds::WithCdr<msg::RobotStatus_>& s,
                                                                      const eprosima::fastdds::dds::SampleInfo& info) {
    const RobotStatus r = dds::from_msg(s);
    // Its writer's participant is the robot's controller: the route of a held forward (CommandPath).
    t_.commands.robot_status(r.robot_id, participant_of(info.publication_handle));
    t_.fleet.update_status(r, std::chrono::steady_clock::now());
    t_.console.forward_raw(kChStatus, s.cdr, true);
  });
}

// Sensor frames and the sim's robot states only pass through to WebSocket clients: nothing else in
// the bridge reads them (the fleet view and the searched area come from statuses, the registry from
// victim candidates). Without the WebSocket server (headless trials) the bridge does not subscribe
// to them at all; with it, their samples are kept as received and decoded only for a client that
// subscribes to what needs the decoded sample (a robot's laser scan, the batch's per-robot states).
void BridgeInputs::subscribe_console_only() {
  if (!t_.console.enabled()) return;
  bytes_reader<msg::SensorFrame_PubSubType>(dds::topic::kSensors, [this](const dds::CdrBytes<msg::SensorFrame_>& f) {
    t_.console.forward_raw(kChSensors, f.cdr, true);
    if (!t_.console.has_scan_subscribers()) return;
    msg::SensorFrame_ m;
    if (!decode<msg::SensorFrame_PubSubType>(f.cdr, m)) return;
    const auto channel = t_.console.scan_channel(m.robot_id());
    if (!channel || !t_.console.has_subscribers(*channel)) return;
    Perception p;
    dds::from_frame(m, p);
    t_.console.publish(*channel, foxglove::laser_scan(p.stamp, m.robot_id(), p.laser), true);
  });
  if (sim::states_batched(profile_.sim)) {
    // The batch (sim.publish.robot_states): the console's channel still carries one
    // rt/usar/sim_robot_state sample per robot, serialized here for a client that subscribes.
    bytes_reader<msg::SimRobotStates_PubSubType>(dds::topic::kSimRobotStates,
                                                 [this](const dds::CdrBytes<msg::SimRobotStates_>& bytes) {
      if (!t_.console.has_subscribers(kChSimState)) return;
      msg::SimRobotStates_ b;
      if (!decode<msg::SimRobotStates_PubSubType>(bytes.cdr, b)) return;
      for (const auto& s : b.states()) t_.console.forward_raw(kChSimState, dds::to_cdr<msg::SimRobotState_PubSubType>(s), true);
    });
  } else {
    bytes_reader<msg::SimRobotState_PubSubType>(dds::topic::kSimRobotState,
                                                [this](const dds::CdrBytes<msg::SimRobotState_>& m) {
                                                  t_.console.forward_raw(kChSimState, m.cdr, true);
                                                });
  }
}

void BridgeInputs::subscribe_knowledge() {
  {
    // Alerts: every one the service publishes, until it retires it (past its resolved history
    // it unregisters the instance, which readers see disposed): then the bridge forgets it too,
    // or it would keep every alert of the mission (found by the soak, docs/reliability.md). A
    // writer that only died (NOT_ALIVE_NO_WRITERS) retires nothing: its successor republishes.
    using Raw = dds::RawCdr<msg::Alert_PubSubType>;
    dds::Reader<Raw>::Options o;
    // The reader's listener thread only (on_sample and on_instance_gone are called from its take loop).
    auto alert_of = std::make_shared<std::map<eprosima::fastrtps::rtps::InstanceHandle_t, std::uint64_t>>();
    o.on_sample = [this, alert_of](const Raw::type& a, const auto& info) {
      (*alert_of)[info.instance_handle] = a.alert_id();
      t_.commands.set_alert({a.alert_id(), a.robot_id(), a.state() != msg::ALERT_RESOLVED,
                             a.state() == msg::ALERT_ACKNOWLEDGED, a.acknowledged_by()});
      t_.console.forward_raw(kChAlerts, a.cdr, false, std::to_string(a.alert_id()));
    };
    o.on_instance_gone = [this, alert_of](const auto& info) {
      if (info.instance_state != eprosima::fastdds::dds::NOT_ALIVE_DISPOSED_INSTANCE_STATE) return;
      const auto it = alert_of->find(info.instance_handle);
      if (it == alert_of->end()) return;
      t_.commands.forget_alert(it->second);
      t_.console.forget(kChAlerts, std::to_string(it->second));
      alert_of->erase(it);
    };
    readers_.push_back(std::make_shared<dds::Reader<Raw>>(participant_, dds::topic::kAlerts, o));
  }
  // The launcher's state of its processes: the console shows a restarting controller on its
  // robots' tabs, and a forward to a process that is not running is not waited for (CommandPath).
  raw_reader<msg::ServiceState_PubSubType>(dds::topic::kServiceStates, [this](const dds::WithCdr<msg::ServiceState_>& s) {
    t_.commands.service_state(s.role(), s.robots(), s.state() == msg::SERVICE_RUNNING);
    t_.console.forward_raw(kChServices, s.cdr, false, s.service());
  });
  raw_reader<msg::AttentionState_PubSubType>(dds::topic::kAttention, [this](const dds::WithCdr<msg::AttentionState_>& a) {
    t_.fleet.update_attention(a.robot_id(), attention_from(a.level()), a.message(), static_cast<int>(a.open_alerts()));
    t_.console.forward_raw(kChAttention, a.cdr, false, a.robot_id());
  });
  raw_reader<msg::BehaviourSet_PubSubType>(dds::topic::kBehaviours, [this](const dds::WithCdr<msg::BehaviourSet_>& b) {
    t_.commands.set_behaviours(from_msg(b));
    t_.console.forward_raw(kChBehaviours, b.cdr, false, b.robot_id());
  });
}

void BridgeInputs::subscribe_victims_and_maps() {
  // Durable in lockstep, with as many batches per robot as the controllers' writers keep (the
  // topic table): this reader gets every batch, also those written before it matched, and a
  // burst of them is not overwritten before it is taken.
  if (controller::candidates_batched(profile_.controller.publish)) {
    // The batch (controller.publish.candidates): each robot's list as its own sample would
    // have come; the console's channel still carries one rt/usar/victim_candidates sample per
    // robot, serialized here.
    reader<msg::VictimCandidatesBatch_PubSubType>(
        dds::topic::kVictimCandidatesBatch, [this](const msg::VictimCandidatesBatch_& b) {
          dds::for_each_robot(b, [this](const msg::VictimCandidates_& m) {
            t_.commands.on_candidates(m.robot_id(), m.tick(), from_msg(m));
            if (t_.console.enabled())
              t_.console.forward_raw(kChCandidates, dds::to_cdr<msg::VictimCandidates_PubSubType>(m), true);
          });
        });
  } else {
    raw_reader<msg::VictimCandidates_PubSubType>(
        dds::topic::kVictimCandidates, [this](const dds::WithCdr<msg::VictimCandidates_>& m) {
          t_.commands.on_candidates(m.robot_id(), m.tick(), from_msg(m));
          t_.console.forward_raw(kChCandidates, m.cdr, true);
        });
  }
  raw_reader<msg::MapUpdate_PubSubType>(dds::topic::kMapUpdates, [this](const dds::WithCdr<msg::MapUpdate_>& m) {
    // Merged by the periodic thread: the DDS thread that delivers every robot's status must not
    // spend its time merging cells.
    if (!t_.maps.receive(m.source(), dds::from_msg(m.info()), m.tick(), m.cells(), m.values())) return;
    // Droppable: a robot's map update only adds hits, and a lost one is made good by the next
    // (map.idl); a full queue drops these before control messages.
    t_.console.forward_raw(kChMapUpdates, m.cdr, true);
  });
}

void BridgeInputs::subscribe_ros2() {
  for (const auto& id : profile_.robot_ids()) {
    reader<geometry_msgs::msg::dds_::Twist_PubSubType>(
        dds::per_robot(dds::topic::kRosCmdVel, id), [this, id](const geometry_msgs::msg::dds_::Twist_& t) {
          const std::string cid = "ros2-cmd_vel-" + std::to_string(t_.commands.next_command_number());
          t_.commands.handle(OperatorCommand{twist_to_joystick({cid, "ros2", id}, t.linear_().x_(), t.angular_().z_(),
                                                               profile_.sim.robot.max_linear,
                                                               profile_.sim.robot.max_angular)},
                             0);
        });
  }
  reader<geometry_msgs::msg::dds_::PoseStamped_PubSubType>(
      dds::topic::kRosGoalPose, [this](const geometry_msgs::msg::dds_::PoseStamped_& p) {
        WaypointCommand w;
        const std::string robot = t_.commands.controlled_robot();
        w.h = {"ros2-goal-" + std::to_string(t_.commands.next_command_number()), "ros2", robot};
        w.points.emplace_back(p.pose_().position_().x_(), p.pose_().position_().y_());
        t_.commands.handle(OperatorCommand{w}, 0);
      });
}

}  // namespace usar::bridge
