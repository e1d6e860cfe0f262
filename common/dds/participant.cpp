#include "common/dds/participant.h"

#include <fastdds/dds/domain/DomainParticipantFactory.hpp>

#include <filesystem>

#include "common/core/log.h"
#include "common/dds/key_filter.h"
#include "common/dds/key_filter_limits.h"
#include "common/dds/qos.h"

namespace usar::dds {

namespace fdds = eprosima::fastdds::dds;

std::vector<std::pair<std::string, std::string>> security_properties(const SecurityConfig& sec) {
  if (!sec.enabled()) return {};
  namespace fs = std::filesystem;
  if (sec.identity.empty())
    throw std::runtime_error("dds.security.dir is set (" + sec.dir +
                             ") but dds.security.identity is empty: name this process's identity, a folder of " +
                             sec.dir + "/identities (the launcher sets it per process; by hand: --set "
                             "dds.security.identity=NAME)");
  const fs::path dir = fs::absolute(sec.dir);
  const fs::path id = dir / "identities" / sec.identity;
  const fs::path files[] = {dir / "ca" / "ca.pem", dir / "ca" / "crl.pem", id / "cert.pem", id / "key.pem",
                            dir / "governance.p7s", dir / "permissions.p7s"};
  for (const auto& f : files)
    if (!fs::is_regular_file(f))
      throw std::runtime_error("DDS Security file " + f.string() + " is missing (identity '" + sec.identity +
                               "'): run ./usar security init --dir " + dir.string());
  // Fast DDS 2.9.1 accepts only file:// URIs ("file:/x" fails with "Unsupported URI format").
  auto uri = [](const fs::path& f) { return "file://" + f.string(); };
  const std::string auth = "dds.sec.auth.builtin.PKI-DH.", access = "dds.sec.access.builtin.Access-Permissions.";
  return {
      {"dds.sec.auth.plugin", "builtin.PKI-DH"},
      {auth + "identity_ca", uri(dir / "ca" / "ca.pem")},
      {auth + "identity_certificate", uri(id / "cert.pem")},
      {auth + "identity_crl", uri(dir / "ca" / "crl.pem")},
      {auth + "private_key", uri(id / "key.pem")},
      {"dds.sec.access.plugin", "builtin.Access-Permissions"},
      {access + "permissions_ca", uri(dir / "ca" / "ca.pem")},
      {access + "governance", uri(dir / "governance.p7s")},
      {access + "permissions", uri(dir / "permissions.p7s")},
      {"dds.sec.crypto.plugin", "builtin.AES-GCM-GMAC"},
  };
}

Participant::Participant(const DdsConfig& dds, const QosRoles& roles, const TimeScale& scale, const std::string& name,
                         fdds::DomainParticipantListener* listener)
    : roles_(roles),
      scale_(scale),
      heartbeat_(dds.heartbeat),
      domain_(dds.domain),
      identity_(dds.security.enabled() ? dds.security.identity : std::string()) {
  auto* factory = fdds::DomainParticipantFactory::get_instance();
  // Entities are enabled on creation; keep the factory default explicit.
  fdds::DomainParticipantFactoryQos fqos;
  fqos.entity_factory().autoenable_created_entities = true;
  factory->set_qos(fqos);
  fdds::DomainParticipantQos qos = participant_qos(dds, name);
  for (const auto& [key, value] : security_properties(dds.security)) qos.properties().properties().emplace_back(key, value);
  participant_ = factory->create_participant(dds.domain, qos, listener, fdds::StatusMask::none());
  if (participant_ == nullptr) {
    std::string why;
    if (dds.security.enabled())
      why = " with DDS Security identity '" + dds.security.identity + "' from " + dds.security.dir +
            " (Fast DDS 2.9.1 does not say why: an expired or revoked certificate, one from another CA, or no grant "
            "for it in permissions.p7s; check with openssl x509 -noout -dates -in .../cert.pem)";
    throw std::runtime_error("could not create DDS participant '" + name + "' on domain " + std::to_string(dds.domain) +
                             why);
  }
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

fdds::Publisher* Participant::publisher(const std::vector<std::string>& partitions) {
  if (partitions.empty()) return publisher_;
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = partitioned_publishers_[partitions];
  if (slot == nullptr) {
    fdds::PublisherQos qos = fdds::PUBLISHER_QOS_DEFAULT;
    for (const auto& name : partitions) qos.partition().push_back(name.c_str());
    slot = participant_->create_publisher(qos);
    if (slot == nullptr) {
      partitioned_publishers_.erase(partitions);
      throw std::runtime_error("could not create a DDS publisher in partition '" + partitions.front() + "'");
    }
  }
  return slot;
}

fdds::Subscriber* Participant::subscriber(const std::vector<std::string>& partitions) {
  if (partitions.empty()) return subscriber_;
  std::lock_guard<std::mutex> lock(mutex_);
  auto& slot = partitioned_subscribers_[partitions];
  if (slot == nullptr) {
    fdds::SubscriberQos qos = fdds::SUBSCRIBER_QOS_DEFAULT;
    for (const auto& name : partitions) qos.partition().push_back(name.c_str());
    slot = participant_->create_subscriber(qos);
    if (slot == nullptr) {
      partitioned_subscribers_.erase(partitions);
      throw std::runtime_error("could not create a DDS subscriber in partition '" + partitions.front() + "'");
    }
  }
  return slot;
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
  const std::string expression = key_filter_expression("key", params.size());
  if (const std::string why = key_filter_too_large(params, keys.size()); !why.empty())
    throw std::runtime_error("could not create key filter on '" + topic->get_name() + "': " + why);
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
