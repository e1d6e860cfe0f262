#include "launcher/service_topic.h"

#include <usar_idl/launchPubSubTypes.h>

#include "common/core/log.h"
#include "common/dds/endpoint.h"

namespace usar::launch {

namespace msg = usar_msgs::msg::dds_;

namespace {

msg::ServiceStateKind_ to_msg(ServiceStateKind k) {
  switch (k) {
    case ServiceStateKind::kRunning: return msg::SERVICE_RUNNING;
    case ServiceStateKind::kRestarting: return msg::SERVICE_RESTARTING;
    case ServiceStateKind::kDown: return msg::SERVICE_DOWN;
    case ServiceStateKind::kStopped: return msg::SERVICE_STOPPED;
  }
  return msg::SERVICE_DOWN;
}

}  // namespace

struct ServiceTopic::Impl {
  dds::Writer<msg::ServiceState_PubSubType> writer;
  explicit Impl(dds::Participant& p) : writer(p, dds::topic::kServiceStates) {}
};

ServiceTopic::ServiceTopic(dds::Participant& participant) : impl_(std::make_unique<Impl>(participant)) {}
ServiceTopic::~ServiceTopic() = default;

void ServiceTopic::publish(const ServiceState& s) {
  msg::ServiceState_ m;
  m.service(s.service);
  m.role(role_name(s.role));
  m.robots(s.robots);
  m.state(to_msg(s.state));
  m.restarts(static_cast<std::uint32_t>(s.restarts));
  m.last_exit(s.last_exit);
  m.text(describe(s));
  if (!impl_->writer.write(m)) log::warn("launch") << "cannot publish the state of " << s.service;
}

}  // namespace usar::launch
