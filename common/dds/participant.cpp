#include "common/dds/participant.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include "common/core/log.h"
#include "common/dds/key_filter.h"
#include "common/dds/qos.h"

namespace usar::dds {

namespace fdds = eprosima::fastdds::dds;

Participant::Participant(const DdsConfig& dds, const QosRoles& roles, const TimeScale& scale, const std::string& name)
    : roles_(roles), scale_(scale), heartbeat_(dds.heartbeat), domain_(dds.domain) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Entities are enabled on creation; keep the factory default explicit.
  fdds::DomainParticipantFactoryQos fqos;
  fqos.entity_factory().autoenable_created_entities = true;
  factory->set_qos(fqos);
  participant_ = factory->create_participant(dds.domain, participant_qos(dds, name));
  if (participant_ == nullptr)
    throw std::runtime_error("could not create DDS participant '" + name + "' on domain " + std::to_string(dds.domain));
  // Registered before any endpoint exists so writers can filter for remote readers.
  if (participant_->register_content_filter_factory(kKeyFilterClass, &key_filter_factory()) != ReturnCode_t::RETCODE_OK) {
    factory->delete_participant(participant_);
    throw std::runtime_error("could not register the USAR_KEY content filter for '" + name + "'");
  }
  publisher_ = participant_->create_publisher(fdds::PUBLISHER_QOS_DEFAULT);
  subscriber_ = participant_->create_subscriber(fdds::SUBSCRIBER_QOS_DEFAULT);
  if (publisher_ == nullptr || subscriber_ == nullptr) {
    participant_->delete_contained_entities();
    factory->delete_participant(participant_);
    throw std::runtime_error("could not create DDS publisher/subscriber for '" + name + "'");
  }
  log::debug("dds") << "participant '" << name << "' joined domain " << dds.domain;
}

Participant::~Participant() {
  if (participant_ == nullptr) return;
  participant_->delete_contained_entities();
  fdds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
}

const TopicInfo& Participant::info(std::string_view name) {
  const TopicInfo* t = find_topic(name);
  if (t == nullptr)
    throw std::runtime_error("topic '" + std::string(name) +
                             "' is not in the topic table (common/dds/topics.h); add it there and to docs/topics.md");
  return *t;
}

void Participant::register_type_locked(fdds::TypeSupport& type) {
  if (!participant_->find_type(type.get_type_name()).empty()) return;  // check_type_locked() vetted it
  if (type.register_type(participant_) != ReturnCode_t::RETCODE_OK)
    throw std::runtime_error("could not register DDS type " + type.get_type_name());
}

fdds::Topic* Participant::create_topic_locked(const std::string& name, fdds::TypeSupport& type) {
  const TopicInfo& t = info(name);
  if (type.get_type_name() != t.type)
    throw std::runtime_error("topic '" + name + "' carries " + std::string(t.type) + ", not " + type.get_type_name());
  register_type_locked(type);
  fdds::Topic* topic = participant_->create_topic(name, type.get_type_name(), fdds::TOPIC_QOS_DEFAULT);
  if (topic == nullptr) throw std::runtime_error("could not create DDS topic '" + name + "'");
  topics_[name] = topic;
  return topic;
}

fdds::ContentFilteredTopic* Participant::key_filtered_topic(fdds::Topic* topic, const std::vector<std::string>& keys) {
  std::lock_guard<std::mutex> lock(mutex_);
  const std::string name = topic->get_name() + "/filtered_" + std::to_string(++filter_counter_);
  const std::vector<std::string> params = key_filter_parameters(keys);
  const std::string expression = key_filter_expression("key", keys.size());
  auto* cft = participant_->create_contentfilteredtopic(name, topic, expression, params, kKeyFilterClass);
  if (cft == nullptr)
    throw std::runtime_error("could not create key filter (" + std::to_string(keys.size()) + " keys) on '" +
                             topic->get_name() + "'");
  return cft;
}

void Participant::delete_filtered_topic(fdds::ContentFilteredTopic* t) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (t != nullptr) participant_->delete_contentfilteredtopic(t);
}

}  // namespace usar::dds
