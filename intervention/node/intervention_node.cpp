#include "intervention/node/intervention_node.h"

#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>

#include <atomic>
#include <map>
#include <mutex>
#include <thread>

#include "common/core/log.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/node/node_main.h"
#include "intervention/core/alert_manager.h"
#include "intervention/core/perception_memory.h"

namespace usar::intervention {

namespace msg = usar_msgs::msg::dds_;

namespace {

msg::AlertSeverity_ to_msg(Severity s) {
  switch (s) {
    case Severity::kInfo: return msg::SEVERITY_INFO;
    case Severity::kWarning: return msg::SEVERITY_WARNING;
    case Severity::kCritical: return msg::SEVERITY_CRITICAL;
  }
  return msg::SEVERITY_WARNING;
}

msg::AlertState_ to_msg(AlertState s) {
  switch (s) {
    case AlertState::kRaised: return msg::ALERT_RAISED;
    case AlertState::kAcknowledged: return msg::ALERT_ACKNOWLEDGED;
    case AlertState::kResolved: return msg::ALERT_RESOLVED;
  }
  return msg::ALERT_RAISED;
}

msg::Alert_ to_msg(const Alert& a) {
  msg::Alert_ m;
  m.alert_id(a.id);
  m.robot_id(a.robot_id);
  m.recogniser(a.recogniser);
  m.kind(a.kind);
  m.severity(to_msg(a.severity));
  m.state(to_msg(a.state));
  m.message(a.message);
  for (const auto& e : a.evidence) {
    msg::Evidence_ ev;
    ev.name(e.name);
    ev.value(e.value);
    m.evidence().push_back(ev);
  }
  m.raised_tick(a.raised_tick);
  m.raised_at(dds::to_msg(a.raised_at));
  m.acknowledged_at(dds::to_msg(a.acknowledged_at));
  m.acknowledged_by(a.acknowledged_by);
  m.resolved_at(dds::to_msg(a.resolved_at));
  m.resolved_by(a.resolved_by);
  m.escalations(a.escalations);
  return m;
}

}  // namespace

struct InterventionNode::Impl {
  const Profile& profile;
  dds::Participant participant;
  dds::Writer<msg::Alert_PubSubType> alert_writer{participant, dds::topic::kAlerts};
  std::unique_ptr<dds::Reader<msg::SensorFrame_PubSubType>> sensor_reader;
  std::unique_ptr<dds::Reader<msg::VelocityCommand_PubSubType>> cmd_reader;
  struct Configured {
    RecogniserConfig config;
    std::unique_ptr<Recogniser> recogniser;
  };
  std::vector<Configured> recognisers;
  std::mutex mutex;  // guards memories and alerts (DDS callbacks)
  std::map<std::string, PerceptionMemory> memories;
  AlertManager alerts;
  std::atomic<bool> stopping{false};

  explicit Impl(const Profile& p) : profile(p), participant(p.dds, p.qos, p.time_scale(), "usar_intervention") {
    for (const auto& rc : p.intervention.recognisers) {
      if (!rc.enabled) continue;
      auto r = make_recogniser(rc);
      if (!r) {
        log::warn("intervention") << "recogniser '" << rc.name << "' of type '" << rc.type
                                  << "' is not implemented in this build; skipped";
        continue;
      }
      recognisers.push_back({rc, std::move(r)});
    }
    dds::Reader<msg::SensorFrame_PubSubType>::Options so;
    so.on_sample = [this](const msg::SensorFrame_& f, const auto&) { on_frame(f); };
    sensor_reader = std::make_unique<dds::Reader<msg::SensorFrame_PubSubType>>(participant, dds::topic::kSensors, so);
    dds::Reader<msg::VelocityCommand_PubSubType>::Options co;
    co.on_sample = [this](const msg::VelocityCommand_& c, const auto&) { on_command(c); };
    cmd_reader = std::make_unique<dds::Reader<msg::VelocityCommand_PubSubType>>(participant, dds::topic::kCmdVel, co);
  }

  void on_frame(const msg::SensorFrame_& f) {
    std::lock_guard<std::mutex> lock(mutex);
    auto [it, inserted] = memories.try_emplace(f.robot_id(), static_cast<std::size_t>(profile.intervention.memory_cycles));
    MemoryCycle c;
    c.tick = f.tick();
    c.stamp = dds::from_msg(f.stamp());
    c.pose = dds::from_msg(f.odom().pose());
    for (const auto& fid : f.fiducials()) c.fiducials.push_back(fid.id());
    it->second.push(std::move(c));
  }

  void on_command(const msg::VelocityCommand_& c) {
    std::lock_guard<std::mutex> lock(mutex);
    auto it = memories.find(c.robot_id());
    if (it == memories.end()) return;
    it->second.set_command(c.tick(), Velocity{c.linear(), c.angular()});
    if (it->second.empty() || it->second.newest().tick != c.tick()) return;
    const SimTime now = it->second.newest().stamp;
    for (const auto& r : recognisers) {
      const Verdict v = r.recogniser->evaluate(it->second);
      if (const Alert* a = alerts.update(c.robot_id(), r.config, v, c.tick(), now)) {
        log::info("intervention") << (a->open() ? "RAISED " : "resolved ") << a->kind << " #" << a->id << " for "
                                  << a->robot_id << ": " << a->message;
        alert_writer.write(to_msg(*a));
      }
    }
  }

  void run(double max_wall_s) {
    log::info("intervention") << recognisers.size() << " recogniser(s) active";
    const auto start = std::chrono::steady_clock::now();
    while (node::keep_running(stopping, start, max_wall_s)) std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
};

InterventionNode::InterventionNode(const Profile& p) : impl_(std::make_unique<Impl>(p)) {}
InterventionNode::~InterventionNode() = default;
void InterventionNode::run(double max_wall_s) { impl_->run(max_wall_s); }
void InterventionNode::stop() { impl_->stopping.store(true); }

}  // namespace usar::intervention
