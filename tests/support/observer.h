#pragma once

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <mutex>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/dds/endpoint.h"
#include "tests/support/process.h"

namespace usar::testing {

/// How long a test waits for an event before it fails. Generous, for a loaded 2-core
/// machine: it only bounds a failure; a passing test never waits that long. A test that
/// asserts a time (a requirement that is itself a time) says so and uses its own bound.
inline constexpr std::chrono::seconds kEventDeadline{30};

/// Waits until every reader matched to `w` has acknowledged every sample `w` wrote (reliable
/// roles: the samples are in those readers' histories); false at the deadline.
template <class PubSubT>
bool acknowledged(const dds::Writer<PubSubT>& w, std::chrono::seconds deadline = kEventDeadline) {
  const eprosima::fastrtps::Duration_t wait(static_cast<std::int32_t>(deadline.count()), 0);
  return w.native()->wait_for_acknowledgments(wait) == eprosima::fastrtps::types::ReturnCode_t::RETCODE_OK;
}

/// Keeps the latest sample of every instance (by `key(msg)`) of one topic.
/// For tests: they may read ground truth, services may not.
template <class PubSubT>
class Latest {
 public:
  using Msg = typename PubSubT::type;
  template <class KeyFn>
  Latest(dds::Participant& p, std::string_view topic, KeyFn key) {
    typename dds::Reader<PubSubT>::Options o;
    o.on_sample = [this, key](const Msg& m, const auto& info) {
      std::lock_guard<std::mutex> l(mutex_);
      latest_[key(m)] = m;
      ++count_[key(m)];
      newest_sequence_ = std::max(newest_sequence_, dds::sequence_of(info));
    };
    reader_ = std::make_unique<dds::Reader<PubSubT>>(p, topic, o);
  }
  bool has(const std::string& k) const {
    std::lock_guard<std::mutex> l(mutex_);
    return latest_.count(k) != 0;
  }
  Msg get(const std::string& k) const {
    std::lock_guard<std::mutex> l(mutex_);
    auto it = latest_.find(k);
    return it == latest_.end() ? Msg{} : it->second;
  }
  std::size_t count(const std::string& k) const {
    std::lock_guard<std::mutex> l(mutex_);
    auto it = count_.find(k);
    return it == count_.end() ? 0 : it->second;
  }
  std::map<std::string, Msg> all() const {
    std::lock_guard<std::mutex> l(mutex_);
    return latest_;
  }
  /// The writer's RTPS sequence number of the newest sample received (0 = none). With one
  /// writer, reliable and in order, a reader that has sequence number S has every sample the
  /// writer sent to it before S: a late joiner that reached a sequence number another reader
  /// saw live has the writer's whole history up to it.
  std::uint64_t newest_sequence() const {
    std::lock_guard<std::mutex> l(mutex_);
    return newest_sequence_;
  }
  int matched() const { return reader_->matched(); }

 private:
  mutable std::mutex mutex_;
  std::map<std::string, Msg> latest_;
  std::map<std::string, std::size_t> count_;
  std::uint64_t newest_sequence_ = 0;
  std::unique_ptr<dds::Reader<PubSubT>> reader_;
};

/// Keeps every sample of one topic, in arrival order.
template <class PubSubT>
class All {
 public:
  using Msg = typename PubSubT::type;
  /// `min_history`: keep at least that many samples per instance (a burst written at once);
  /// `durable`: transient-local, so samples written before this reader matched arrive too.
  All(dds::Participant& p, std::string_view topic, int min_history = 0, bool durable = false) {
    typename dds::Reader<PubSubT>::Options o;
    if (min_history > 0 || durable) {
      QosRole role = p.roles().get(dds::Participant::info(topic).role);
      role.history_depth = std::max(role.history_depth, min_history);
      if (durable) role.durability = Durability::kTransientLocal;
      o.role = role;
    }
    o.on_sample = [this](const Msg& m, const auto&) {
      std::lock_guard<std::mutex> l(mutex_);
      all_.push_back(m);
    };
    reader_ = std::make_unique<dds::Reader<PubSubT>>(p, topic, o);
  }
  std::vector<Msg> get() const {
    std::lock_guard<std::mutex> l(mutex_);
    return all_;
  }
  std::size_t size() const {
    std::lock_guard<std::mutex> l(mutex_);
    return all_.size();
  }
  int matched() const { return reader_->matched(); }
  template <class Pred>
  std::size_t count(Pred pred) const {
    std::lock_guard<std::mutex> l(mutex_);
    return static_cast<std::size_t>(std::count_if(all_.begin(), all_.end(), pred));
  }
  /// The first sample that satisfies `pred`, if one arrived.
  template <class Pred>
  std::optional<Msg> first(Pred pred) const {
    std::lock_guard<std::mutex> l(mutex_);
    auto it = std::find_if(all_.begin(), all_.end(), pred);
    return it == all_.end() ? std::nullopt : std::optional<Msg>(*it);
  }
  /// Waits until a sample that satisfies `pred` arrived and returns the first, or nothing at the deadline.
  template <class Pred>
  std::optional<Msg> wait_for(Pred pred, std::chrono::milliseconds deadline = kEventDeadline) const {
    std::optional<Msg> out;
    wait_until([&] { return (out = first(pred)).has_value(); }, deadline);
    return out;
  }

 private:
  mutable std::mutex mutex_;
  std::vector<Msg> all_;
  std::unique_ptr<dds::Reader<PubSubT>> reader_;
};

/// A command id not used before in this process: `prefix` and a number.
inline std::string fresh_id(const std::string& prefix) {
  static std::atomic<int> n{0};
  return prefix + std::to_string(++n);
}

/// Sends a command under a fresh id (`id_prefix` and a number; `send(id)` writes it) and returns
/// the first of `replies` to it; if none came within `resend`, sends it again under a new id: a
/// reply writer that has not matched this reader yet drops the reply (each side matches the
/// other on its own schedule). Nothing after `deadline`. For commands that change nothing when
/// repeated (probes), or with `resend` >= `deadline` (one id, one command).
template <class ReplyPubSubT, class Send>
std::optional<typename ReplyPubSubT::type> request(const All<ReplyPubSubT>& replies, Send send,
                                                   std::chrono::milliseconds resend = std::chrono::seconds(3),
                                                   std::chrono::milliseconds deadline = kEventDeadline,
                                                   const std::string& id_prefix = "probe-") {
  const auto end = std::chrono::steady_clock::now() + deadline;
  do {
    const std::string id = fresh_id(id_prefix);
    send(id);
    if (auto r = replies.wait_for([&](const auto& x) { return x.command_id() == id; }, resend)) return r;
  } while (std::chrono::steady_clock::now() < end);
  return std::nullopt;
}

}  // namespace usar::testing
