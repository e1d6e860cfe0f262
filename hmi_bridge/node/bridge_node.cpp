#include "hmi_bridge/node/bridge_node.h"

#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>

#include <atomic>
#include <mutex>
#include <thread>

#include "common/core/log.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/node/node_main.h"
#include "hmi_bridge/core/fleet_view.h"

namespace usar::bridge {

namespace msg = usar_msgs::msg::dds_;

namespace {

const char* mode_name(msg::Mode_ m) {
  switch (m) {
    case msg::MODE_AUTONOMOUS: return "autonomous";
    case msg::MODE_TELEOPERATED: return "teleoperated";
    case msg::MODE_WEIGHTED: return "weighted";
    case msg::MODE_BEHAVIOUR_SWITCHING: return "behaviour_switching";
    case msg::MODE_BEHAVIOUR_WEIGHTING: return "behaviour_weighting";
  }
  return "?";
}

}  // namespace

struct BridgeNode::Impl {
  const Profile& profile;
  dds::Participant participant;
  std::mutex mutex;
  FleetView fleet;
  std::unique_ptr<dds::Reader<msg::RobotStatus_PubSubType>> status_reader;
  std::unique_ptr<dds::Reader<msg::Alert_PubSubType>> alert_reader;
  std::atomic<bool> stopping{false};

  explicit Impl(const Profile& p) : profile(p), participant(p.dds, p.qos, p.time_scale(), "usar_hmi_bridge") {
    dds::Reader<msg::RobotStatus_PubSubType>::Options so;
    so.on_sample = [this](const msg::RobotStatus_& s, const auto&) {
      RobotSummary r;
      r.robot_id = s.robot_id();
      r.tick = s.tick();
      r.stamp = dds::from_msg(s.stamp());
      r.pose = dds::from_msg(s.pose());
      r.mode = mode_name(s.mode());
      r.behaviour = s.behaviour();
      r.fsm_state = s.fsm_state();
      r.linear = s.linear();
      r.angular = s.angular();
      r.stop_reason = s.stop_reason();
      std::lock_guard<std::mutex> lock(mutex);
      fleet.update_status(r);
    };
    status_reader = std::make_unique<dds::Reader<msg::RobotStatus_PubSubType>>(participant, dds::topic::kStatus, so);
    dds::Reader<msg::Alert_PubSubType>::Options ao;
    ao.on_sample = [this](const msg::Alert_& a, const auto&) {
      std::lock_guard<std::mutex> lock(mutex);
      fleet.alert_changed(a.robot_id(), a.state() != msg::ALERT_RESOLVED, a.message());
    };
    alert_reader = std::make_unique<dds::Reader<msg::Alert_PubSubType>>(participant, dds::topic::kAlerts, ao);
  }

  void run(double max_wall_s) {
    const auto start = std::chrono::steady_clock::now();
    auto last_print = start;
    const double period = profile.hmi.status_print_period_s;
    while (node::keep_running(stopping, start, max_wall_s)) {
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
      if (period <= 0) continue;
      const auto now = std::chrono::steady_clock::now();
      if (std::chrono::duration<double>(now - last_print).count() < period) continue;
      last_print = now;
      std::lock_guard<std::mutex> lock(mutex);
      for (const auto& line : fleet.status_lines()) log::info("hmi") << line;
    }
  }
};

BridgeNode::BridgeNode(const Profile& p) : impl_(std::make_unique<Impl>(p)) {}
BridgeNode::~BridgeNode() = default;
void BridgeNode::run(double max_wall_s) { impl_->run(max_wall_s); }
void BridgeNode::stop() { impl_->stopping.store(true); }

}  // namespace usar::bridge
