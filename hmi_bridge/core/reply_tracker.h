#pragma once

#include <chrono>
#include <deque>
#include <functional>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "hmi_bridge/core/command_ledger.h"
#include "hmi_bridge/core/commands.h"

namespace usar::bridge {

/// Guarantees exactly one reply per operator command. Commands the bridge
/// forwards to a robot (or the intervention service) wait here for that
/// component's verdict; if none arrives within the timeout the operator gets
/// a rejection saying so, and a late verdict is dropped. Command ids are
/// remembered per operator (CommandLedger) so a repeated id is never executed twice.
class ReplyTracker {
 public:
  using Clock = std::chrono::steady_clock;

  /// `live_wait_s` > 0 (lockstep: sim.clock.lockstep_wedged_s): a forward whose recipient is
  /// still alive (expire()'s `alive`) waits for its verdict past `timeout_s`, up to that long.
  explicit ReplyTracker(double timeout_s, std::size_t remembered_ids = 20000, std::size_t verdicts_per_operator = 1000,
                        double live_wait_s = 0.0)
      : timeout_(seconds(timeout_s)),
        live_wait_(seconds(live_wait_s)),
        ledger_(remembered_ids, verdicts_per_operator) {}

  /// Records a command id (no digest); false if (operator, id) is remembered.
  bool admit(const CommandHeader& h) { return ledger_.admit(h, {}).seen == CommandLedger::Seen::kNew; }
  /// The remembered ids, their commands' digests and verdicts.
  CommandLedger& ledger() { return ledger_; }
  const CommandLedger& ledger() const { return ledger_; }

  /// Registers a command forwarded at `now`, waiting for its verdict.
  void forward(const OperatorCommand& c, Clock::time_point now);

  /// Registers a command forwarded as several member commands (e.g. an
  /// emergency stop for every robot, one per robot, with ids `member_ids`).
  /// The operator gets one reply: accepted once every member was accepted,
  /// else rejected naming the members that refused or did not answer.
  void forward_group(const OperatorCommand& c, const std::vector<std::pair<std::string, std::string>>& members,
                     Clock::time_point now);

  /// A verdict from a robot or service. Returns the reply to relay to the
  /// operator, or nullopt if it answers nothing pending (unknown, already
  /// answered, or too late).
  std::optional<Reply> complete(const Reply& verdict);

  /// Why a forward whose time ran out was never sent (RouteGate::drop()), or nullopt if it was.
  using HeldReason = std::function<std::optional<std::string>(const CommandLedger::Key&)>;
  /// Whether the recipient of the forward (operator, command id) is still alive: for a sent one,
  /// RouteGate::reaches(); for a held one, whether its controller is starting (RouteGate::held_for_running()).
  using Alive = std::function<bool(const CommandLedger::Key&)>;
  /// Rejections for forwarded commands whose time ran out by `now`: "R did not answer within T s"
  /// for a sent one, "R's controller is not reachable yet (...) after T s" for one `held` says was
  /// never sent. With a live wait (the constructor), a forward `alive` says is still alive waits
  /// past the timeout, up to the live wait (then T is the live wait); a gone one gets the timeout.
  std::vector<Reply> expire(Clock::time_point now, const HeldReason& held = {}, const Alive& alive = {});

  std::size_t pending() const { return pending_.size(); }
  /// Whether (operator, command id) (a group member's own id) still waits for its verdict.
  bool waiting(const CommandLedger::Key& k) const { return pending_.count(k) > 0; }

  using Key = CommandLedger::Key;  ///< (operator, command id)
  /// The remembered ids, oldest first (the duplicate window).
  const std::deque<Key>& window() const { return ledger_.window(); }
  /// Ids admitted since construction (restored ones included): the journal's high-water mark.
  std::uint64_t admitted_total() const { return ledger_.admitted_total(); }

 private:
  struct Pending {
    Reply template_reply;  ///< kind, robot, ids
    Clock::time_point deadline;       ///< forwarded + timeout
    Clock::time_point live_deadline;  ///< forwarded + live wait: the bound for a live recipient
    std::string group;     ///< command id of the parent, for group members
    std::string member;    ///< the member's label (robot id), for group members
  };
  struct Group {
    Reply template_reply;
    std::size_t outstanding = 0;
    std::vector<std::string> refusals;
  };
  static Clock::duration seconds(double s) {
    return std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(s));
  }
  Clock::duration timeout_;
  Clock::duration live_wait_;
  CommandLedger ledger_;
  std::map<Key, Pending> pending_;
  std::map<Key, Group> groups_;
  std::optional<Reply> finish_member(const Pending& p, bool accepted, const std::string& why);
};

}  // namespace usar::bridge
