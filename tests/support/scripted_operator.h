#pragma once

#include <usar_idl/behaviourPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdint>
#include <map>
#include <memory>
#include <optional>
#include <string>
#include <thread>
#include <vector>

#include "common/dds/endpoint.h"
#include "tests/support/observer.h"

namespace usar::testing {

/// How a ScriptedOperator sends and waits (the defaults are the tests' and the soak's).
struct ScriptedOperatorOptions {
  /// A command unanswered this long is sent again under a new id (a reply writer may match
  /// late); >= `deadline`: each command is sent once, under one id.
  std::chrono::milliseconds resend{std::chrono::seconds(3)};
  /// How long a command (and until_accepted()) waits for its reply before it gives up.
  std::chrono::milliseconds deadline{kEventDeadline};
  /// until_accepted(): the pause after a refusal before the next attempt.
  std::chrono::milliseconds refused_pause{0};
  /// Replies transient-local (a reader that matched late still gets the replies kept).
  bool durable_replies = false;
  /// Command ids: this prefix and a number unique in the process.
  std::string id_prefix = "probe-";
};

/// A scripted operator on the bridge's operator API (DDS), shared by the fault injection
/// (integration_launcher_test, `./usar faults`) and the soak (`./usar soak`): it sends
/// waypoints, gain edits and victim labels, each under a fresh command id until the bridge
/// answers (a reply writer may match late), remembers what was accepted, and checks at the end
/// that every accepted command was answered exactly once.
class ScriptedOperator {
 public:
  using Reply = usar_msgs::msg::dds_::CommandReply_;

  ScriptedOperator(dds::Participant& p, std::string operator_id, ScriptedOperatorOptions options = {});

  /// True once the bridge's command readers and reply writer matched this operator's endpoints.
  bool matched() const;
  /// How many times every command writer matched a new reader (a restarted bridge's): the
  /// fewest over the writers.
  int bridge_matches() const;

  /// One WAYPOINT_ADD of (x, y) (m, world frame) for `robot`; the reply, or nothing within kEventDeadline.
  std::optional<Reply> waypoint(const std::string& robot, double x, double y);
  /// WAYPOINT_CLEAR for `robot`.
  std::optional<Reply> clear_waypoints(const std::string& robot);
  /// BEHAVIOUR_SET_PARAM: `param` of `schema` in `behaviour` of `robot` set to `value`.
  std::optional<Reply> set_param(const std::string& robot, const std::string& behaviour, const std::string& schema,
                                 const std::string& param, double value);
  /// Labels victim `victim_id` of the registry.
  std::optional<Reply> label(std::uint32_t victim_id, usar_msgs::msg::dds_::VictimLabel_ label);

  /// Repeats `send` (one of the above) until the bridge accepts it, or nothing within the
  /// options' deadline: a bridge that just restarted refuses a robot it has not heard from yet.
  /// The last reply is in `last` (a refusal's reason, for the failure message).
  template <class Send>
  std::optional<Reply> until_accepted(Send send, std::optional<Reply>* last = nullptr) {
    // Nothing is sent once the deadline passed (wait_until() would try once more after it).
    const auto end = std::chrono::steady_clock::now() + options_.deadline;
    std::optional<Reply> r;
    bool ok = false;
    for (bool first = true; !ok && std::chrono::steady_clock::now() < end; first = false) {
      if (!first && options_.refused_pause.count() > 0) {
        std::this_thread::sleep_for(std::min<std::chrono::steady_clock::duration>(
            options_.refused_pause, end - std::chrono::steady_clock::now()));
        if (std::chrono::steady_clock::now() >= end) break;
      }
      r = send();
      ok = r && r->status() == usar_msgs::msg::dds_::REPLY_ACCEPTED;
    }
    if (last != nullptr) *last = r;
    return ok ? r : std::nullopt;
  }

  /// The victim registry as the bridge publishes it (victim id -> record).
  std::map<std::uint32_t, usar_msgs::msg::dds_::VictimRecord_> registry() const;

  /// Command ids the bridge accepted, in order.
  const std::vector<std::string>& accepted() const { return accepted_; }
  /// Every command id written (a resent command's too), in order.
  const std::vector<std::string>& sent() const { return sent_; }
  /// Every reply read on the operators' reply topic (any operator's), in arrival order.
  std::vector<Reply> replies() const { return replies_.get(); }
  /// Commands answered (accepted or refused) and those that got no reply at all.
  std::size_t answered() const { return answered_; }
  std::size_t refused() const { return answered_ - accepted_.size(); }
  std::size_t unanswered() const { return unanswered_; }
  /// Refusals by kind and reason ("waypoint: ..." -> how many).
  const std::map<std::string, std::size_t>& refusals() const { return refusals_; }
  /// Accepted command ids with a number of replies other than one (id, replies).
  std::vector<std::pair<std::string, std::size_t>> not_answered_once() const;

 private:
  template <class W, class M>
  std::optional<Reply> send(W& writer, M m);

  std::string operator_id_;
  ScriptedOperatorOptions options_;
  std::atomic<int> waypoint_matches_{0}, behaviour_matches_{0}, label_matches_{0};
  All<usar_msgs::msg::dds_::CommandReply_PubSubType> replies_;
  Latest<usar_msgs::msg::dds_::VictimRecord_PubSubType> registry_;
  dds::Writer<usar_msgs::msg::dds_::WaypointCommand_PubSubType> waypoints_;
  dds::Writer<usar_msgs::msg::dds_::BehaviourCommand_PubSubType> behaviour_;
  dds::Writer<usar_msgs::msg::dds_::VictimLabelCommand_PubSubType> labels_;
  std::vector<std::string> accepted_;
  std::vector<std::string> sent_;
  std::map<std::string, std::size_t> refusals_;
  std::size_t answered_ = 0, unanswered_ = 0;
};

}  // namespace usar::testing
