#pragma once

#include <fastdds/dds/core/status/StatusMask.hpp>
#include <fastdds/dds/publisher/DataWriter.hpp>
#include <fastdds/dds/publisher/DataWriterListener.hpp>
#include <fastdds/dds/subscriber/DataReader.hpp>
#include <fastdds/dds/subscriber/DataReaderListener.hpp>
#include <fastdds/dds/subscriber/SampleInfo.hpp>
#include <fastrtps/rtps/common/WriteParams.h>
#include <atomic>
#include <cstdint>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/dds/key_filter.h"
#include "common/dds/participant.h"
#include "common/dds/qos.h"

namespace usar::dds {

/// The partitions a reader of `topic_name` that names none reads: in the secure profile every
/// robot's partition for velocity commands (their writers are per robot, docs/security.md);
/// otherwise none (the default partition, as without security).
inline std::vector<std::string> read_partitions(const Participant& p, std::string_view topic_name) {
  if (p.secure() && topic_name == topic::kCmdVel) return {std::string(kAnyRobotPartition)};
  return {};
}

/// " in partition 'a', 'b'" for an error message; empty for none.
inline std::string in_partitions(const std::vector<std::string>& partitions) {
  std::string out;
  for (const auto& name : partitions) out += (out.empty() ? " in partition '" : ", '") + name + "'";
  return out;
}

/// Why an endpoint of a secure participant may be refused, for an error message; empty without security.
inline std::string security_hint(const Participant& p) {
  if (!p.secure()) return {};
  return " (DDS Security identity '" + p.identity() +
         "': its grant in permissions.p7s does not allow this topic and partition; see docs/security.md, "
         "\"Permissions\")";
}

/// A typed DataWriter on a table topic, with the topic's QoS role and, in lockstep, what the
/// stream needs there (TopicInfo::lockstep; Participant::endpoint_role()) (RAII).
/// Listeners are attached to the writer itself (never only to the participant:
/// Fast DDS 2.9.1 can crash when a participant listener alone handles a missed deadline).
template <class PubSubT>
class Writer final : private eprosima::fastdds::dds::DataWriterListener {
 public:
  using Msg = typename PubSubT::type;

  struct Options {
    /// Replaces the table role (tests); the stream's lockstep needs still apply on top.
    std::optional<QosRole> role;
    bool asynchronous = false;     ///< send from Fast DDS's thread (large samples)
    std::function<void()> on_deadline_missed;
    std::function<void(int matched)> on_matched;
    /// Every publication-matched event with Fast DDS's status: `last_subscription_handle` is the
    /// reader that matched (current_count_change > 0) or went (< 0).
    std::function<void(const eprosima::fastdds::dds::PublicationMatchedStatus&)> on_match_status;
    /// MANUAL_BY_TOPIC roles: this writer did not assert its liveliness within the lease.
    std::function<void()> on_liveliness_lost;
    /// The writer's DDS partitions (its own Publisher); empty = the default partition. The
    /// secure profile puts each robot's velocity commands in dds::robot_partition(id).
    std::vector<std::string> partitions;
  };

  Writer(Participant& p, std::string_view topic_name, Options opts = {}) : p_(p), opts_(std::move(opts)) {
    auto* topic = p.topic<PubSubT>(topic_name, Participant::Use::kWrite);
    const QosRole role = p.endpoint_role(topic_name, opts_.role);
    auto qos = writer_qos(role, p.time_scale(), p.heartbeat());
    with_memory_policy(qos, PubSubT().m_typeSize);
    if (opts_.asynchronous) qos.publish_mode().kind = eprosima::fastdds::dds::ASYNCHRONOUS_PUBLISH_MODE;
    publisher_ = p.publisher(opts_.partitions);
    writer_ = publisher_->create_datawriter(topic, qos, this, eprosima::fastdds::dds::StatusMask::all());
    if (writer_ == nullptr)
      throw std::runtime_error("could not create DDS writer on '" + std::string(topic_name) + "'" +
                               in_partitions(opts_.partitions) + security_hint(p));
  }
  ~Writer() override {
    if (writer_ != nullptr) {
      writer_->set_listener(nullptr);
      publisher_->delete_datawriter(writer_);
    }
  }
  Writer(const Writer&) = delete;
  Writer& operator=(const Writer&) = delete;

  /// Publishes one sample; false if Fast DDS refused it (never throws).
  bool write(const Msg& m) { return writer_->write(const_cast<Msg*>(&m)); }
  /// Publishes one sample and returns the RTPS sequence number it was given (what a reader sees
  /// as SampleInfo::sample_identity), or 0 if Fast DDS refused it.
  std::uint64_t write_sequenced(const Msg& m) {
    eprosima::fastrtps::rtps::WriteParams params;
    if (!writer_->write(const_cast<Msg*>(&m), params)) return 0;
    return static_cast<std::uint64_t>(params.sample_identity().sequence_number().to64long());
  }
  /// Disposes the instance whose key fields `m` holds.
  bool dispose(const Msg& m) {
    return writer_->dispose(const_cast<Msg*>(&m), eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) ==
           ReturnCode_t::RETCODE_OK;
  }
  /// Unregisters the instance whose key fields `m` holds: the writer forgets it
  /// (late joiners no longer receive it) and, with the default autodispose,
  /// current readers see it disposed.
  bool unregister(const Msg& m) {
    return writer_->unregister_instance(const_cast<Msg*>(&m), eprosima::fastrtps::rtps::c_InstanceHandle_Unknown) ==
           ReturnCode_t::RETCODE_OK;
  }
  /// Asserts liveliness (MANUAL_BY_TOPIC roles) without writing.
  bool assert_liveliness() { return writer_->assert_liveliness() == ReturnCode_t::RETCODE_OK; }
  /// Number of matched readers.
  int matched() const { return matched_.load(); }
  eprosima::fastdds::dds::DataWriter* native() const { return writer_; }

 private:
  void on_publication_matched(eprosima::fastdds::dds::DataWriter*,
                              const eprosima::fastdds::dds::PublicationMatchedStatus& s) override {
    matched_.store(s.current_count);
    if (opts_.on_matched) opts_.on_matched(s.current_count);
    if (opts_.on_match_status) opts_.on_match_status(s);
  }
  void on_offered_deadline_missed(eprosima::fastdds::dds::DataWriter*,
                                  const eprosima::fastdds::dds::OfferedDeadlineMissedStatus&) override {
    if (opts_.on_deadline_missed) opts_.on_deadline_missed();
  }
  void on_liveliness_lost(eprosima::fastdds::dds::DataWriter*,
                          const eprosima::fastdds::dds::LivelinessLostStatus&) override {
    if (opts_.on_liveliness_lost) opts_.on_liveliness_lost();
  }

  Participant& p_;
  Options opts_;
  eprosima::fastdds::dds::Publisher* publisher_ = nullptr;
  eprosima::fastdds::dds::DataWriter* writer_ = nullptr;
  std::atomic<int> matched_{0};
};

/// A typed DataReader on a table topic, with the topic's QoS role and, in lockstep, what the
/// stream needs there, exactly as its writers get them (Participant::endpoint_role()) (RAII).
///
/// Two ways to consume: give `on_sample` and every valid sample is delivered on
/// Fast DDS's listener thread (keep the callback short); or leave it empty, get
/// `on_data_ready` as a wake-up, and call take_next() from your own thread.
/// Either way ReturnCode and SampleInfo::valid_data are checked here, once.
template <class PubSubT>
class Reader final : private eprosima::fastdds::dds::DataReaderListener {
 public:
  using Msg = typename PubSubT::type;
  using Info = eprosima::fastdds::dds::SampleInfo;

  struct Options {
    /// Replaces the table role (tests); the stream's lockstep needs still apply on top.
    std::optional<QosRole> role;
    /// Only samples whose key (first member, e.g. robot_id) is one of these; empty = all.
    std::vector<std::string> keys;
    std::function<void(const Msg&, const Info&)> on_sample;
    std::function<void()> on_data_ready;
    std::function<void(const Info&)> on_instance_gone;  ///< disposed or no writers left
    std::function<void(const eprosima::fastdds::dds::RequestedDeadlineMissedStatus&)> on_deadline_missed;
    std::function<void(const eprosima::fastdds::dds::LivelinessChangedStatus&)> on_liveliness_changed;
    std::function<void(int matched)> on_matched;
    /// Each change of the matched writers, with the one that (un)matched (last_publication_handle).
    std::function<void(const eprosima::fastdds::dds::SubscriptionMatchedStatus&)> on_match_status;
    /// The reader's DDS partitions (its own Subscriber); empty = read_partitions(): the default
    /// partition, or in the secure profile every robot's for velocity commands.
    std::vector<std::string> partitions;
  };

  Reader(Participant& p, std::string_view topic_name, Options opts = {}) : p_(p), opts_(std::move(opts)) {
    if (opts_.partitions.empty()) opts_.partitions = read_partitions(p, topic_name);
    auto* topic = p.topic<PubSubT>(topic_name);
    eprosima::fastdds::dds::TopicDescription* desc = topic;
    if (!opts_.keys.empty()) {
      filtered_ = p.key_filtered_topic(topic, opts_.keys);
      desc = filtered_;
    }
    // The deadline only where a missed one is acted on (reader_role: its cost grows with the robots).
    const QosRole role = reader_role(p.endpoint_role(topic_name, opts_.role), static_cast<bool>(opts_.on_deadline_missed));
    release_scratch_ = role.payloads_on_demand;
    auto qos = reader_qos(role, p.time_scale());
    with_memory_policy(qos, PubSubT().m_typeSize);
    subscriber_ = p.subscriber(opts_.partitions);
    reader_ = subscriber_->create_datareader(desc, qos, this, eprosima::fastdds::dds::StatusMask::all());
    if (reader_ == nullptr)
      throw std::runtime_error("could not create DDS reader on '" + std::string(topic_name) + "'" +
                               in_partitions(opts_.partitions) + security_hint(p));
  }
  ~Reader() override {
    if (reader_ != nullptr) {
      reader_->set_listener(nullptr);
      subscriber_->delete_datareader(reader_);
    }
    if (filtered_ != nullptr) p_.delete_filtered_topic(filtered_);
  }
  Reader(const Reader&) = delete;
  Reader& operator=(const Reader&) = delete;

  /// Takes the next valid sample into `out` (reusing its storage). Returns false
  /// when none is left. Invalid samples (instance state changes) are reported to
  /// on_instance_gone and skipped.
  bool take_next(Msg& out, Info& info) { return take_from(reader_, out, info); }
  int matched() const { return matched_.load(); }
  eprosima::fastdds::dds::DataReader* native() const { return reader_; }

  /// Changes which keys a key-filtered reader (Options::keys) passes; as many
  /// keys as it was created with. Writers of this vendor filter on the new
  /// keys once discovery has told them (samples in flight are still filtered
  /// here). False if this reader has no key filter or Fast DDS refused.
  bool set_keys(const std::vector<std::string>& keys) {
    if (filtered_ == nullptr || keys.size() != opts_.keys.size()) return false;
    return filtered_->set_expression_parameters(key_filter_parameters(keys)) == ReturnCode_t::RETCODE_OK;
  }

 private:
  bool take_from(eprosima::fastdds::dds::DataReader* r, Msg& out, Info& info) {
    if (r == nullptr) return false;
    while (r->take_next_sample(&out, &info) == ReturnCode_t::RETCODE_OK) {
      if (info.valid_data) return true;
      if (opts_.on_instance_gone) opts_.on_instance_gone(info);
    }
    return false;
  }
  // Takes from the reader Fast DDS passes in, not from reader_: a matched writer's
  // data can arrive while create_datareader() is still returning, before reader_
  // is assigned (that race crashed usar_bridge and usar_intervention in trials).
  void on_data_available(eprosima::fastdds::dds::DataReader* r) override {
    if (opts_.on_sample) {
      Info info;
      while (take_from(r, scratch_, info)) {
        opts_.on_sample(scratch_, info);
        // A role whose samples grow in a run (map snapshots) leaves no buffer at its largest sample.
        if (release_scratch_) scratch_ = Msg{};
      }
    } else if (opts_.on_data_ready) {
      opts_.on_data_ready();
    }
  }
  void on_subscription_matched(eprosima::fastdds::dds::DataReader*,
                               const eprosima::fastdds::dds::SubscriptionMatchedStatus& s) override {
    matched_.store(s.current_count);
    if (opts_.on_matched) opts_.on_matched(s.current_count);
    if (opts_.on_match_status) opts_.on_match_status(s);
  }
  void on_requested_deadline_missed(eprosima::fastdds::dds::DataReader*,
                                    const eprosima::fastdds::dds::RequestedDeadlineMissedStatus& s) override {
    if (opts_.on_deadline_missed) opts_.on_deadline_missed(s);
  }
  void on_liveliness_changed(eprosima::fastdds::dds::DataReader*,
                             const eprosima::fastdds::dds::LivelinessChangedStatus& s) override {
    if (opts_.on_liveliness_changed) opts_.on_liveliness_changed(s);
  }

  Participant& p_;
  Options opts_;
  eprosima::fastdds::dds::Subscriber* subscriber_ = nullptr;
  eprosima::fastdds::dds::ContentFilteredTopic* filtered_ = nullptr;
  eprosima::fastdds::dds::DataReader* reader_ = nullptr;
  Msg scratch_{};  ///< the sample on_sample() sees, reused (its buffers kept) unless release_scratch_
  bool release_scratch_ = false;  ///< QosRole::payloads_on_demand: scratch_ emptied after each sample
  std::atomic<int> matched_{0};
};

/// The writer's RTPS sequence number of a sample; 0 if Fast DDS does not say (an unknown one
/// would read as a huge number and open a progress gate for good).
inline std::uint64_t sequence_of(const eprosima::fastdds::dds::SampleInfo& info) {
  const auto& sn = info.sample_identity.sequence_number();
  if (sn.high < 0 || sn == eprosima::fastrtps::rtps::SequenceNumber_t::unknown()) return 0;
  return static_cast<std::uint64_t>(sn.to64long());
}

}  // namespace usar::dds
