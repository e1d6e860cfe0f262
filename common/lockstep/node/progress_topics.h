#pragma once

#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <functional>
#include <optional>
#include <string_view>
#include <utility>

#include "common/dds/endpoint.h"
#include "common/dds/topics.h"
#include "common/lockstep/progress_gate.h"

namespace usar::lockstep::node {

/// The progress topics, each with its wire type (one conversion per message, both ways).
template <class PubSubT>
struct ProgressTopic;

/// The bridge's victim registry: decided through a tick (rt/usar/victim_registry/progress).
template <>
struct ProgressTopic<usar_msgs::msg::dds_::RegistryProgress_PubSubType> {
  static constexpr std::string_view kName = dds::topic::kRegistryProgress;
  static Progress from_msg(const usar_msgs::msg::dds_::RegistryProgress_& m) {
    return {m.decided_through(), m.registry_sequence()};
  }
  static void fill(const Progress& p, usar_msgs::msg::dds_::RegistryProgress_& m) {
    m.decided_through(p.through);
    m.registry_sequence(p.sequence);
  }
};

/// The intervention service's alerts: processed through a tick (rt/usar/alerts/progress).
template <>
struct ProgressTopic<usar_msgs::msg::dds_::AlertProgress_PubSubType> {
  static constexpr std::string_view kName = dds::topic::kAlertProgress;
  static Progress from_msg(const usar_msgs::msg::dds_::AlertProgress_& m) {
    return {m.processed_through(), m.alert_sequence()};
  }
  static void fill(const Progress& p, usar_msgs::msg::dds_::AlertProgress_& m) {
    m.processed_through(p.through);
    m.alert_sequence(p.sequence);
  }
};

/// A producer's side of a ProgressGate: publishes, after the records it covers, how far its
/// records are decided, each tick once (a reader keeps only the newest).
template <class PubSubT>
class ProgressWriter {
 public:
  explicit ProgressWriter(dds::Participant& p) : writer_(p, ProgressTopic<PubSubT>::kName) {}

  /// Publishes that every record decided through `through` was written, the last with the
  /// records' writer's sequence number `sequence`, if `through` is newer than the last published
  /// (`again`: also the same tick, with records added to it since). True if it was published.
  bool publish(Tick through, std::uint64_t sequence, bool again = false) {
    if (published_ && (again ? through < *published_ : through <= *published_)) return false;
    ProgressTopic<PubSubT>::fill(Progress{through, sequence}, msg_);
    if (!writer_.write(msg_)) return false;
    published_ = through;
    return true;
  }
  /// The newest tick published (none yet: nothing).
  std::optional<Tick> published() const { return published_; }
  int matched() const { return writer_.matched(); }

 private:
  dds::Writer<PubSubT> writer_;
  typename PubSubT::type msg_;
  std::optional<Tick> published_;
};

/// A consumer's side: the producer's progress, for its ProgressGate. Give `on_progress` and
/// every sample is delivered on Fast DDS's listener thread; or leave it empty, get
/// `on_data_ready` as a wake-up, and take() from your own thread.
template <class PubSubT>
class ProgressReader {
 public:
  struct Options {
    std::function<void(const Progress&)> on_progress;
    std::function<void()> on_data_ready;
    std::function<void(int matched)> on_matched;  ///< the producer's progress writer came or went
  };

  ProgressReader(dds::Participant& p, Options o) : reader_(p, ProgressTopic<PubSubT>::kName, reader_options(std::move(o))) {}

  /// The next progress sample, if any (pull mode).
  bool take(Progress& out) {
    typename dds::Reader<PubSubT>::Info info;
    if (!reader_.take_next(scratch_, info)) return false;
    out = ProgressTopic<PubSubT>::from_msg(scratch_);
    return true;
  }
  /// Matched progress writers: the producer is there.
  int matched() const { return reader_.matched(); }

 private:
  static typename dds::Reader<PubSubT>::Options reader_options(Options o) {
    typename dds::Reader<PubSubT>::Options ro;
    if (o.on_progress)
      ro.on_sample = [f = std::move(o.on_progress)](const typename PubSubT::type& m, const auto&) {
        f(ProgressTopic<PubSubT>::from_msg(m));
      };
    ro.on_data_ready = std::move(o.on_data_ready);
    ro.on_matched = std::move(o.on_matched);
    return ro;
  }
  dds::Reader<PubSubT> reader_;
  typename PubSubT::type scratch_;
};

using RegistryProgressWriter = ProgressWriter<usar_msgs::msg::dds_::RegistryProgress_PubSubType>;
using RegistryProgressReader = ProgressReader<usar_msgs::msg::dds_::RegistryProgress_PubSubType>;
using AlertProgressWriter = ProgressWriter<usar_msgs::msg::dds_::AlertProgress_PubSubType>;
using AlertProgressReader = ProgressReader<usar_msgs::msg::dds_::AlertProgress_PubSubType>;

}  // namespace usar::lockstep::node
