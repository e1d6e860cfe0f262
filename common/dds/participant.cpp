#include "common/dds/participant.h"

#include <arpa/inet.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstdint>

#include <filesystem>
#include <fstream>
#include <iterator>
#include <mutex>
#include <set>

#include "common/core/log.h"
#include "common/core/rtps_ports.h"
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

namespace {

// Says once per process and domain when the domain's RTPS ports lie in the kernel's ephemeral
// port range (rtps::ephemeral_overlap): the failure it explains comes later, from elsewhere, and
// names only a port.
void warn_if_ports_ephemeral(int domain) {
  static std::mutex mutex;
  static std::set<int> warned;
  std::ifstream in("/proc/sys/net/ipv4/ip_local_port_range");
  const std::string text{std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
  const auto range = rtps::parse_port_range(text);
  if (!range) return;  // not Linux, or not readable: nothing to say
  const std::string why = rtps::ephemeral_overlap(domain, *range);
  if (why.empty()) return;
  std::lock_guard<std::mutex> lock(mutex);
  if (warned.insert(domain).second) log::warn("dds") << why;
}

// A socket that does not share its port (no SO_REUSEADDR: typically one the kernel gave another
// process as an ephemeral port) on the domain's discovery multicast port keeps Fast DDS from
// binding it, and Fast DDS 2.9.1 says nothing: the participant runs, deaf to multicast discovery,
// and finds no peer until that socket closes. Probed after the participant exists, by binding the
// port as a sharer would (SO_REUSEADDR, as Fast DDS and Cyclone DDS bind it): that fails only when
// a socket that does not share holds it.
void check_discovery_port(const DdsConfig& dds, const std::string& name) {
  if (dds.discovery.mode != DiscoveryMode::kMulticast || dds.transport == Transport::kShm) return;
  const int port = rtps::discovery_multicast_port(dds.domain);
  const int fd = ::socket(AF_INET, SOCK_DGRAM | SOCK_CLOEXEC, 0);
  if (fd < 0) return;
  const int one = 1;
  ::setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &one, sizeof one);
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(port));
  addr.sin_addr.s_addr = htonl(INADDR_ANY);
  const bool held = ::bind(fd, reinterpret_cast<const sockaddr*>(&addr), sizeof addr) != 0 && errno == EADDRINUSE;
  ::close(fd);
  if (held)
    log::error("dds") << "participant '" << name << "' on domain " << dds.domain << ": its discovery port UDP " << port
                      << " is held by a socket that does not share it (another process's; the kernel gives ports of "
                         "net.ipv4.ip_local_port_range to any socket), so it receives no multicast discovery and finds "
                         "no peer until that socket closes (ss -uapn 'sport = :"
                      << port << "' names the holder; docs/deployment.md, \"Ports and firewalls\")";
}

}  // namespace

Participant::Participant(const DdsConfig& dds, const QosRoles& roles, const TimeScale& scale, const std::string& name,
                         fdds::DomainParticipantListener* listener)
    : roles_(roles),
      scale_(scale),
      heartbeat_(dds.heartbeat),
      domain_(dds.domain),
      identity_(dds.security.enabled() ? dds.security.identity : std::string()) {
  warn_if_ports_ephemeral(dds.domain);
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
  check_discovery_port(dds, name);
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
