#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <fastdds/dds/publisher/Publisher.hpp>
#include <fastdds/dds/subscriber/Subscriber.hpp>
#include <fastdds/dds/topic/ContentFilteredTopic.hpp>
#include <fastdds/dds/topic/Topic.hpp>
#include <fastdds/dds/topic/TypeSupport.hpp>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <string_view>
#include <typeinfo>
#include <utility>
#include <vector>

#include "common/core/dds_config.h"
#include "common/dds/raw_cdr.h"
#include "common/dds/topics.h"

namespace usar::dds {

/// The DomainParticipantQos properties that turn on DDS Security (PKI-DH authentication with
/// the CA's CRL, Access-Permissions, AES-GCM-GMAC) for `sec`'s identity, as file:// URIs;
/// empty when security is off. Throws std::runtime_error naming a missing file or key.
std::vector<std::pair<std::string, std::string>> security_properties(const SecurityConfig& sec);

/// Owns one DomainParticipant with one Publisher and one Subscriber (RAII).
/// Every topic is created through topic<T>(), which refuses names that are not
/// in the topic table (common/dds/topics.h) or whose type does not match it.
/// Readers and writers must be destroyed before their Participant.
class Participant {
 public:
  /// Joins DDS. `name` appears in discovery (and in tools like fastdds/ddsls). `listener` (if
  /// set; no status in its mask, it must outlive the participant) hears of every peer from the
  /// first one: given at the creation, not attached after it, when a discovery must not be
  /// missed (PeerAuthentication). Throws std::runtime_error if any entity cannot be created.
  Participant(const DdsConfig& dds, const QosRoles& roles, const TimeScale& scale, const std::string& name,
              eprosima::fastdds::dds::DomainParticipantListener* listener = nullptr);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;

  /// Who will use a topic: the type support it needs depends on it (see topic()).
  enum class Use { kRead, kWrite };

  /// The topic `name` with type support `PubSubT`, created on first use.
  ///
  /// A type name has one type support per participant, the first one
  /// registered. A RawCdr<T> registration (readers that keep the received
  /// bytes) serves plain T writers too, but not plain T readers, and a plain T
  /// registration cannot serve RawCdr<T> readers: such a mix throws, naming the
  /// type. Register a RawCdr<T> with register_type() before creating plain T
  /// writers when one participant needs both.
  template <class PubSubT>
  eprosima::fastdds::dds::Topic* topic(std::string_view name, Use use = Use::kRead) {
    std::lock_guard<std::mutex> lock(mutex_);
    check_type_locked<PubSubT>(use);
    const std::string key(name);
    if (auto it = topics_.find(key); it != topics_.end()) return it->second;
    eprosima::fastdds::dds::TypeSupport type(new PubSubT());
    return create_topic_locked(key, type);
  }

  /// Registers `PubSubT` for its type name now (see topic()); a no-op if that
  /// exact type support is registered already.
  template <class PubSubT>
  void register_type() {
    std::lock_guard<std::mutex> lock(mutex_);
    check_type_locked<PubSubT>(Use::kRead);
    eprosima::fastdds::dds::TypeSupport type(new PubSubT());
    register_type_locked(type);
  }

  /// A view of `topic` restricted to samples whose first member (the key,
  /// e.g. robot_id) is one of `keys` (common/dds/key_filter.h). The
  /// participant owns it until delete_filtered_topic().
  eprosima::fastdds::dds::ContentFilteredTopic* key_filtered_topic(eprosima::fastdds::dds::Topic* topic,
                                                                   const std::vector<std::string>& keys);
  void delete_filtered_topic(eprosima::fastdds::dds::ContentFilteredTopic* t);

  eprosima::fastdds::dds::DomainParticipant* native() const { return participant_; }
  eprosima::fastdds::dds::Publisher* publisher() const { return publisher_; }
  eprosima::fastdds::dds::Subscriber* subscriber() const { return subscriber_; }
  /// The Publisher (Subscriber) whose PartitionQosPolicy is `partitions` (DDS puts partitions
  /// on these, not on endpoints), created on first use and owned here; the default one for an
  /// empty list. Throws std::runtime_error if Fast DDS cannot create it.
  eprosima::fastdds::dds::Publisher* publisher(const std::vector<std::string>& partitions);
  eprosima::fastdds::dds::Subscriber* subscriber(const std::vector<std::string>& partitions);
  /// Whether this participant joined with a DDS Security identity (dds.security.dir set).
  bool secure() const { return !identity_.empty(); }
  /// Its DDS Security identity (a folder of dds.security.dir/identities); empty without.
  const std::string& identity() const { return identity_; }
  const QosRoles& roles() const { return roles_; }
  const TimeScale& time_scale() const { return scale_; }
  /// Whether this participant runs in lockstep (its profile's clock): lockstep streams then get
  /// what they need there (TopicInfo::lockstep) at both ends.
  bool lockstep() const { return scale_.lockstep; }
  /// The QoS role every writer and reader of topic `name` gets here: the table's role (or
  /// `replacement`), with the stream's lockstep needs in lockstep (throws for unknown names).
  QosRole endpoint_role(std::string_view name, const std::optional<QosRole>& replacement = std::nullopt) const {
    const TopicInfo& t = info(name);
    return dds::endpoint_role(t, replacement ? *replacement : roles_.get(t.role), lockstep());
  }
  const HeartbeatConfig& heartbeat() const { return heartbeat_; }
  int domain() const { return domain_; }

  /// QoS role of a topic in the table (throws for unknown names).
  static const TopicInfo& info(std::string_view name);

 private:
  eprosima::fastdds::dds::Topic* create_topic_locked(const std::string& name, eprosima::fastdds::dds::TypeSupport& type);
  void register_type_locked(eprosima::fastdds::dds::TypeSupport& type);

  template <class PubSubT>
  void check_type_locked(Use use) {
    const PubSubT probe;
    eprosima::fastdds::dds::TypeSupport registered = participant_->find_type(probe.getName());
    if (registered.empty()) return;
    const auto& have = typeid(*registered.get());
    if (have == typeid(PubSubT)) return;
    if constexpr (!is_raw_cdr<PubSubT>::value) {
      if (use == Use::kWrite && have == typeid(RawCdr<PubSubT>)) return;  // the raw one serializes a plain sample
    }
    throw std::runtime_error(std::string("DDS type ") + probe.getName() +
                             " is registered on this participant with a different type support: a " +
                             (is_raw_cdr<PubSubT>::value ? "raw-CDR reader needs it registered first"
                                                         : "plain reader cannot share it with raw-CDR readers") +
                             " (Participant::register_type)");
  }

  QosRoles roles_;
  TimeScale scale_;
  HeartbeatConfig heartbeat_;
  int domain_ = 0;
  std::string identity_;
  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  std::mutex mutex_;
  std::map<std::string, eprosima::fastdds::dds::Topic*> topics_;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Publisher*> partitioned_publishers_;
  std::map<std::vector<std::string>, eprosima::fastdds::dds::Subscriber*> partitioned_subscribers_;
  int filter_counter_ = 0;
};

}  // namespace usar::dds
