#include "launcher/monitor.h"

#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <cstdio>
#include <map>
#include <mutex>
#include <utility>

#include "common/dds/convert.h"
#include "common/dds/endpoint.h"

namespace usar::launch {

namespace msg = usar_msgs::msg::dds_;

namespace {

const char* attention_name(msg::AttentionLevel_ a) {
  switch (a) {
    case msg::ATTENTION_OK: return "ok";
    case msg::ATTENTION_NEEDS_ATTENTION: return "NEEDS ATTENTION";
    case msg::ATTENTION_OPERATOR_IN_CONTROL: return "operator in control";
    case msg::ATTENTION_OFFLINE: return "OFFLINE";
  }
  return "?";
}

}  // namespace

struct StatusMonitor::Impl {
  struct Row {
    bool has_status = false;
    RobotStatus status;
    bool has_attention = false;
    msg::AttentionState_ attention;
  };
  dds::Participant& participant;
  mutable std::mutex mutex;
  std::map<std::string, Row> rows;
  msg::SimClock_ clock;
  bool has_clock = false;
  std::map<std::string, ServiceState> services;  ///< by service name
  std::map<std::string, std::string> robot_service;  ///< robot -> its controller process
  std::unique_ptr<dds::Reader<msg::RobotStatus_PubSubType>> status;
  std::unique_ptr<dds::Reader<msg::AttentionState_PubSubType>> attention;
  std::unique_ptr<dds::Reader<msg::SimClock_PubSubType>> clock_reader;

  explicit Impl(dds::Participant& p) : participant(p) {
    dds::Reader<msg::RobotStatus_PubSubType>::Options so;
    so.on_sample = [this](const msg::RobotStatus_& s, const auto&) {
      RobotStatus latest = dds::from_msg(s);
      std::lock_guard<std::mutex> lock(mutex);
      auto& r = rows[latest.robot_id];
      r.status = std::move(latest);
      r.has_status = true;
    };
    status = std::make_unique<dds::Reader<msg::RobotStatus_PubSubType>>(participant, dds::topic::kStatus, so);
    dds::Reader<msg::AttentionState_PubSubType>::Options ao;
    ao.on_sample = [this](const msg::AttentionState_& a, const auto&) {
      std::lock_guard<std::mutex> lock(mutex);
      auto& r = rows[a.robot_id()];
      r.attention = a;
      r.has_attention = true;
    };
    attention = std::make_unique<dds::Reader<msg::AttentionState_PubSubType>>(participant, dds::topic::kAttention, ao);
    dds::Reader<msg::SimClock_PubSubType>::Options co;
    co.on_sample = [this](const msg::SimClock_& c, const auto&) {
      std::lock_guard<std::mutex> lock(mutex);
      clock = c;
      has_clock = true;
    };
    clock_reader = std::make_unique<dds::Reader<msg::SimClock_PubSubType>>(participant, dds::topic::kClock, co);
  }
};

StatusMonitor::StatusMonitor(dds::Participant& p) : impl_(std::make_unique<Impl>(p)) {}
StatusMonitor::~StatusMonitor() = default;

void StatusMonitor::set_service(const ServiceState& s) {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  impl_->services[s.service] = s;
  for (const auto& r : s.robots) {
    impl_->robot_service[r] = s.service;
    impl_->rows[r];  // a robot whose controller never published still gets its line
  }
}

std::vector<std::string> StatusMonitor::lines() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  std::vector<std::string> out;
  char buf[600];
  if (impl_->has_clock) {
    std::snprintf(buf, sizeof buf, "sim t=%.1f s  tick %llu  %.1fx real time", dds::from_msg(impl_->clock.stamp()).seconds(),
                  static_cast<unsigned long long>(impl_->clock.tick()), impl_->clock.real_time_factor());
    out.emplace_back(buf);
  } else {
    out.emplace_back("sim: waiting for the clock");
  }
  for (const auto& [name, s] : impl_->services) {
    if (s.role == ServiceRole::kController || s.state == ServiceStateKind::kRunning) continue;
    out.push_back(name + ": " + describe(s));
  }
  for (const auto& [id, r] : impl_->rows) {
    const ServiceState* controller = nullptr;
    if (auto it = impl_->robot_service.find(id); it != impl_->robot_service.end())
      controller = &impl_->services.at(it->second);
    if (controller && controller->state != ServiceStateKind::kRunning) {
      out.push_back(id + ": " + describe(*controller));
      continue;
    }
    if (!r.has_status) {
      std::snprintf(buf, sizeof buf, "%-9s no status yet", id.c_str());
    } else {
      const auto& s = r.status;
      std::string state = r.has_attention ? attention_name(r.attention.level()) : "ok";
      if (r.has_attention && !r.attention.message().empty()) state += ": " + r.attention.message();
      if (!s.stop_reason.empty()) state = "STOPPED: " + s.stop_reason;
      std::snprintf(buf, sizeof buf, "%-9s (%5.2f, %5.2f) %5.2f m/s  %s/%s/%s  %s", id.c_str(), s.pose.x, s.pose.y,
                    s.linear, control_mode_name(s.mode), s.behaviour.c_str(), s.fsm_state.c_str(), state.c_str());
    }
    std::string line = buf;
    if (controller && controller->restarts > 0) line += "  [" + describe(*controller) + "]";
    out.push_back(std::move(line));
  }
  return out;
}

FleetView StatusMonitor::view() const {
  std::lock_guard<std::mutex> lock(impl_->mutex);
  FleetView v;
  char buf[200];
  if (impl_->has_clock) {
    std::snprintf(buf, sizeof buf, "sim t=%.1f s  %.1fx real time", dds::from_msg(impl_->clock.stamp()).seconds(),
                  impl_->clock.real_time_factor());
    v.clock = buf;
  } else {
    v.clock = "sim: waiting for the clock";
  }
  for (const auto& [name, s] : impl_->services) {
    if (s.role == ServiceRole::kController || s.state == ServiceStateKind::kRunning) continue;
    v.services.push_back(name + ": " + describe(s));
  }
  for (const auto& [id, r] : impl_->rows) {
    RobotView rv;
    rv.id = id;
    rv.has_status = r.has_status;
    if (r.has_status) {
      rv.mode = control_mode_name(r.status.mode);
      rv.behaviour = r.status.behaviour;
      rv.speed_mps = r.status.linear;
    }
    rv.urgency = r.has_status ? Urgency::kOk : Urgency::kNoStatus;
    rv.attention = r.has_status ? "ok" : "no status yet";
    if (r.has_attention) {
      switch (r.attention.level()) {
        case msg::ATTENTION_OK: break;
        case msg::ATTENTION_NEEDS_ATTENTION: rv.urgency = Urgency::kNeedsAttention; break;
        case msg::ATTENTION_OPERATOR_IN_CONTROL: rv.urgency = Urgency::kOperatorInControl; break;
        case msg::ATTENTION_OFFLINE: rv.urgency = Urgency::kOffline; break;
      }
      if (r.attention.level() != msg::ATTENTION_OK) rv.attention = attention_name(r.attention.level());
      if (r.attention.level() != msg::ATTENTION_OK) rv.alert = r.attention.message();
    }
    if (r.has_status && !r.status.stop_reason.empty()) {
      rv.urgency = Urgency::kStopped;
      rv.attention = "STOPPED";
      rv.alert = r.status.stop_reason;
    }
    if (auto it = impl_->robot_service.find(id); it != impl_->robot_service.end()) {
      const ServiceState& c = impl_->services.at(it->second);
      if (c.state != ServiceStateKind::kRunning) {
        rv.urgency = Urgency::kServiceDown;
        rv.attention = c.state == ServiceStateKind::kRestarting ? "RESTARTING" : "CONTROLLER DOWN";
        rv.alert = describe(c);
      }
    }
    v.robots.push_back(std::move(rv));
  }
  return v;
}

}  // namespace usar::launch
