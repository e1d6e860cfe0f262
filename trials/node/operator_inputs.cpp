#include "trials/node/operator_inputs.h"

#include <utility>

#include "common/core/log.h"
#include "common/dds/convert.h"
#include "common/dds/perception_convert.h"
#include "common/dds/topics.h"

namespace usar::trials {

namespace {

namespace msg = usar_msgs::msg::dds_;

AlertView alert_view_of(const msg::Alert_& a) {
  AlertView v;
  v.id = a.alert_id();
  v.robot_id = a.robot_id();
  v.kind = a.kind();
  v.severity = a.severity() == msg::SEVERITY_CRITICAL ? 2 : a.severity() == msg::SEVERITY_WARNING ? 1 : 0;
  v.acknowledged = a.state() == msg::ALERT_ACKNOWLEDGED;
  v.raised_at = dds::from_msg(a.raised_at());
  return v;
}

}  // namespace

// The readers in the order the operator has always created them; the lockstep progress
// readers only in lockstep. In lockstep the map is the robots' own updates (durable at both
// ends, the topic table: every update a status names arrives, also one sent before this reader
// matched), merged here by the bridge's merge; in real time the bridge's merged map.
OperatorInputs::OperatorInputs(dds::Participant& p, std::optional<OperatorConsole::Lockstep> lockstep,
                               std::string operator_id)
    : lockstep_(lockstep.has_value()),
      operator_id_(std::move(operator_id)),
      console_(lockstep),
      clock_r_(p, dds::topic::kClock, clock_options()),
      world_r_(p, dds::topic::kWorldInfo, world_options()),
      status_r_(p, dds::topic::kStatus, status_options()),
      fleet_r_(p, dds::topic::kFleet, fleet_options()),
      alert_r_(p, dds::topic::kAlerts, alert_options()),
      victim_r_(p, dds::topic::kVictimRegistry, victim_options()),
      registry_progress_r_(lockstep_ ? registry_progress(p) : nullptr),
      alert_progress_r_(lockstep_ ? alert_progress(p) : nullptr),
      map_r_(p, lockstep_ ? dds::topic::kMapUpdates : dds::topic::kMergedMap, map_options()),
      frame_r_(p, dds::topic::kSensors, frame_options()),
      reply_r_(p, dds::topic::kOpReplies, reply_options()) {}

void OperatorInputs::wait(std::unique_lock<std::mutex>& lock) { changed_.wait_for(lock, std::chrono::milliseconds(20)); }

bool OperatorInputs::watch_camera(const std::string& robot) { return frame_r_.set_keys({robot}); }

OperatorInputs::ClockReader::Options OperatorInputs::clock_options() {
  ClockReader::Options o;
  o.on_sample = [this](const msg::SimClock_& m, const auto&) {
    std::lock_guard<std::mutex> guard(mutex_);
    console_.on_clock(dds::from_msg(m.stamp()));
  };
  return o;
}

OperatorInputs::WorldReader::Options OperatorInputs::world_options() {
  WorldReader::Options o;
  o.on_sample = [this](const msg::WorldInfo_& m, const auto&) {
    std::vector<std::string> ids;
    for (const auto& r : m.robots()) ids.push_back(r.robot_id());
    update([&] { console_.on_world(m.width(), m.height(), std::move(ids)); });
  };
  return o;
}

OperatorInputs::StatusReader::Options OperatorInputs::status_options() {
  StatusReader::Options o;
  o.on_sample = [this](const msg::RobotStatus_& m, const auto&) {
    RobotStatus s = dds::from_msg(m);
    update([&] { console_.on_status(std::move(s)); });
  };
  return o;
}

OperatorInputs::FleetReader::Options OperatorInputs::fleet_options() {
  FleetReader::Options o;
  o.on_sample = [this](const msg::FleetState_& m, const auto&) {
    std::lock_guard<std::mutex> guard(mutex_);
    for (const auto& fr : m.robots()) console_.on_fleet(fr.robot_id(), fr.online());
  };
  return o;
}

OperatorInputs::AlertReader::Options OperatorInputs::alert_options() {
  AlertReader::Options o;
  o.on_sample = [this](const msg::Alert_& a, const auto& info) {
    const AlertView v = alert_view_of(a);
    update([&] { console_.on_alert(dds::sequence_of(info), v, a.state() == msg::ALERT_RESOLVED); });
  };
  // An alert left the retention window (unregistered).
  o.on_instance_gone = [this](const auto& info) { update([&] { console_.on_alert_gone(dds::sequence_of(info)); }); };
  return o;
}

OperatorInputs::VictimReader::Options OperatorInputs::victim_options() {
  VictimReader::Options o;
  o.on_sample = [this](const msg::VictimRecord_& m, const auto& info) {
    const RegistryRecord r = dds::from_msg(m);
    update([&] { console_.on_victim(dds::sequence_of(info), r); });
  };
  o.on_instance_gone = [this](const auto& info) { update([&] { console_.on_victim_gone(dds::sequence_of(info)); }); };
  return o;
}

// Lockstep: how far the bridge has decided the registry, and the intervention its alerts.
std::unique_ptr<lockstep::node::RegistryProgressReader> OperatorInputs::registry_progress(dds::Participant& p) {
  lockstep::node::RegistryProgressReader::Options o;
  o.on_progress = [this](const lockstep::Progress& pr) { update([&] { console_.on_registry_progress(pr); }); };
  return std::make_unique<lockstep::node::RegistryProgressReader>(p, o);
}

std::unique_ptr<lockstep::node::AlertProgressReader> OperatorInputs::alert_progress(dds::Participant& p) {
  lockstep::node::AlertProgressReader::Options o;
  o.on_progress = [this](const lockstep::Progress& pr) { update([&] { console_.on_alert_progress(pr); }); };
  return std::make_unique<lockstep::node::AlertProgressReader>(p, o);
}

OperatorInputs::MapReader::Options OperatorInputs::map_options() {
  MapReader::Options o;
  o.on_sample = [this](const msg::MapUpdate_& m, const auto&) {
    const GridGeometry g = dds::from_msg(m.info());
    update([&] { console_.on_map(m.source(), m.seq(), m.full_snapshot(), g, m.tick(), m.cells(), m.values()); });
  };
  return o;
}

// The vision panel: the camera's blobs (colours are true within the identification range; the
// model only trusts them within its label range). It shows the attended robot's camera only, so
// in real time the reader is key-filtered to that robot (the sim's writer filters: the other
// robots' frames are not delivered here at all), and re-keyed when the operator turns to another
// robot. No robot ("" matches none) until the operator has one. In lockstep every frame comes,
// only the attended robot's is used: a key filter switched during a tick would miss the next frames.
OperatorInputs::FrameReader::Options OperatorInputs::frame_options() {
  FrameReader::Options o;
  if (!lockstep_) o.keys = {""};
  o.on_sample = [this](const msg::SensorFrame_& f, const auto&) {
    Perception per;
    dds::from_frame(f, per);
    {
      std::lock_guard<std::mutex> guard(mutex_);
      console_.on_frame(f.robot_id(), f.tick(), std::move(per.blobs));
    }
    if (lockstep_) changed_.notify_all();
  };
  return o;
}

OperatorInputs::ReplyReader::Options OperatorInputs::reply_options() {
  ReplyReader::Options o;
  o.on_sample = [this](const msg::CommandReply_& m, const auto&) {
    if (m.operator_id() != operator_id_) return;
    const bool accepted = m.status() == msg::REPLY_ACCEPTED;
    if (!accepted) log::debug("operator") << m.command_id() << " rejected: " << m.reason();
    update([&] { console_.on_reply(m.command_id(), accepted); });
  };
  return o;
}

}  // namespace usar::trials
