#pragma once

#include <chrono>
#include <cstdint>
#include <map>
#include <optional>
#include <string>
#include <utility>
#include <variant>
#include <vector>

#include "common/core/sim_time.h"
#include "hmi_bridge/core/commands.h"
#include "hmi_bridge/core/fleet_knowledge.h"
#include "hmi_bridge/core/interaction_counter.h"
#include "hmi_bridge/core/operator_intake.h"
#include "hmi_bridge/core/reply_tracker.h"
#include "hmi_bridge/core/route_gate.h"
#include "hmi_bridge/core/victim_registry.h"

namespace usar::bridge {

/// Write `command` on the topic of `route` (a `*` emergency stop arrives as one per robot).
struct ForwardAction {
  Route route = Route::kJoystick;
  OperatorCommand command;
};
/// Publish the registry's record `victim_id` (it changed).
struct PublishVictimAction {
  std::uint32_t victim_id = 0;
};
/// Lockstep: publish the registry's progress again for the same tick (an operator's label).
struct PublishRegistryProgressAction {};
/// Send `reply` to the operator (it is already counted). `ws_client` is the WebSocket client the
/// command came from (0: none); `counts` (lockstep only) are the interaction counts as of this
/// reply, to publish at once.
struct ReplyAction {
  Reply reply;
  std::uint64_t ws_client = 0;
  bool publish_counts = false;
  std::vector<InteractionCounter::Snapshot> counts;
};
using GatewayAction = std::variant<ForwardAction, PublishVictimAction, PublishRegistryProgressAction, ReplyAction>;
/// What to do, in this order.
using GatewayActions = std::vector<GatewayAction>;

/// The bridge's decisions on operator commands, without any middleware: command ids as
/// idempotency keys (CommandLedger: a re-sent id gets its verdict again, marked as a replay, and
/// is never applied twice; an id naming another command is refused), validation,
/// selection, labels, where a command is forwarded (the `*` e-stop fanned out per robot), which
/// replies go at once and which wait for the controller's (or intervention service's) verdict,
/// and the interaction counts of every reply. Every admitted or refused command gets exactly one
/// ReplyAction, now or from verdict()/expire(), except commands over an operator's rate limit,
/// which OperatorIntake refuses before they reach the gateway: the first of each report window
/// comes here as a refusal to answer (handle(const IntakeItem&)), the others of the window are
/// only counted as rejections (refused_silently()) and get none. A re-send of a remembered id is not a second
/// command: it gets the verdict again, marked as a replay and not counted (a re-send while the
/// verdict is pending gets it once the verdict comes, after the first reply); it passed the
/// operator's rate limit in OperatorIntake like any command. A forward to a robot whose
/// controller's reader has not matched the bridge's writer yet is held (RouteGate) until it has,
/// at most the reply timeout. In lockstep a sent forward waits for its verdict past the reply
/// timeout (up to `live_reply_wait_s`) while its recipient is alive (RouteGate::reaches(): the
/// lockstep's rule, lockstep::PeerLiveness, on the bridge's readers), and a held one waits for
/// its route as long while a supervisor says its controller runs (RouteGate::held_for_running(): starting), so a loaded
/// machine does not change the operator's outcomes; a gone recipient (or a held forward nobody
/// vouches for) gets the reply timeout. Not thread-safe: its owner serialises the calls.
class CommandGateway {
 public:
  using Clock = std::chrono::steady_clock;

  struct Options {
    double reply_timeout_s = 2.0;
    double joystick_idle_s = 0.5;
    ValidationLimits limits;
    /// Counts go out with every reply; labels republish the registry's progress; a joystick
    /// deflection ends only at its release (no wall-clock idleness: InteractionCounter).
    bool lockstep = false;
    std::size_t command_ids = 20000;           ///< ids remembered (all operators), oldest forgotten first
    std::size_t verdicts_per_operator = 1000;  ///< of those, each operator's newest answered ids keep their verdict
    /// Hold a forward until its route is up (RouteGate); false: write it at once (the behaviour
    /// that loses a first command to a controller that just started; tests' control case only).
    bool hold_until_route_up = true;
    /// > reply_timeout_s (lockstep: sim.clock.lockstep_wedged_s): a sent forward whose recipient
    /// is alive (a held one whose controller a supervisor says runs) waits up to this long; 0:
    /// reply_timeout_s for every forward (real time).
    double live_reply_wait_s = 0.0;
  };

  explicit CommandGateway(const Options& o);

  /// A decoded operator command from `ws_client` (0: DDS). `decision_time` stamps a label;
  /// `knowledge` is what the bridge knows of the fleet; a label is applied to `registry`.
  GatewayActions handle(const OperatorCommand& c, std::uint64_t ws_client, const FleetKnowledge& knowledge,
                        VictimRegistry& registry, SimTime decision_time, Clock::time_point now);
  /// A command that did not decode (e.g. an out-of-range enum): rejected, still one reply.
  GatewayActions malformed(const CommandHeader& h, const std::string& why, Clock::time_point now);
  /// What OperatorIntake handed on: a refusal it decided (rejected with its reason, not kept as the
  /// id's verdict), else the command as handle() or the malformed message as malformed().
  GatewayActions handle(const IntakeItem& item, const FleetKnowledge& knowledge, VictimRegistry& registry,
                        SimTime decision_time, Clock::time_point now);
  /// Commands OperatorIntake refused without a reply: counted as rejections of their operators.
  void refused_silently(const std::map<std::string, std::uint64_t>& by_operator);
  /// A robot's or service's verdict on a forwarded command.
  GatewayActions verdict(const Reply& v, Clock::time_point now);
  /// Rejections for forwarded commands whose verdict did not come in time.
  GatewayActions expire(Clock::time_point now);
  /// `robot`'s status came from DDS participant `p` (every status sample): the held forwards it released.
  GatewayActions status_from(const std::string& robot, const ParticipantKey& p);
  /// The bridge's writer on `route` matched (or lost) a reader of participant `p`: the held forwards it released.
  GatewayActions reader_changed(Route route, const ParticipantKey& p, bool matched);
  /// A supervisor says the process of `role` ("controller", hosting `robots`; "intervention") runs
  /// or not (rt/usar/launch/services): a forward to one that does not is not waited for past the
  /// timeout; a forward held for a controller that runs (starting) is.
  void supervisor_says(const std::string& role, const std::vector<std::string>& robots, bool running);
  /// A client message refused before it became a command (too large, unparsable): counted as a rejection.
  void refuse_message(const std::string& operator_id) { counter_.rejected(operator_id); }

  /// The robot the latest select named ("" before any).
  const std::string& controlled_robot() const { return controlled_robot_; }
  /// The robot `operator_id` selected last, else controlled_robot().
  const std::string& selected_by(const std::string& operator_id) const;
  const InteractionCounter& counter() const { return counter_; }
  const ReplyTracker& tracker() const { return tracker_; }
  /// After a restart: the remembered command ids with their digests and verdicts (oldest first)
  /// and the interaction counts.
  void restore(const std::vector<CommandLedger::Entry>& command_ids,
               const std::vector<InteractionCounter::Snapshot>& counts) {
    tracker_.ledger().restore(command_ids);
    counter_.restore(counts);
  }
  /// Re-sent ids answered with their kept verdict (or that it is no longer kept) since construction.
  std::uint64_t replays() const { return replays_; }
  const ValidationLimits& limits() const { return options_.limits; }
  std::size_t pending() const { return tracker_.pending(); }
  const RouteGate& routes() const { return routes_; }

 private:
  /// `verdict`: `r` answers an admitted command (the ledger keeps it for re-sends of its id).
  void finish(const Reply& r, std::uint64_t ws_client, Clock::time_point now, GatewayActions& out,
              bool verdict = true);
  /// A re-sent id's reply: not counted, not kept again.
  void replay(const Reply& r, std::uint64_t ws_client, GatewayActions& out);
  /// What a re-send of the id `c` names gets, if it was seen before; false: `c` is new.
  bool resent(const OperatorCommand& c, std::uint64_t ws_client, Clock::time_point now, GatewayActions& out);
  void forward(const OperatorCommand& c, Clock::time_point now, GatewayActions& out,
               const FleetKnowledge& knowledge);
  /// Writes `c` on `route` now if the route is up, else holds it.
  void route(Route route, const OperatorCommand& c, GatewayActions& out);
  void released(std::vector<std::pair<Route, OperatorCommand>> forwards, GatewayActions& out);
  /// Writes `c` on `route` now, remembering its recipient (live wait only).
  void send(Route route, OperatorCommand c, GatewayActions& out);

  Options options_;
  RouteGate routes_;
  ReplyTracker tracker_;
  InteractionCounter counter_;
  std::map<std::string, std::string> selected_by_operator_;
  std::string controlled_robot_;
  std::map<std::pair<std::string, std::string>, std::uint64_t> ws_origin_;  ///< (operator, command id) -> client
  std::uint64_t replays_ = 0;
  std::map<std::pair<std::string, std::string>, std::vector<std::uint64_t>> resent_while_pending_;  ///< -> clients
  std::map<CommandLedger::Key, RouteGate::Recipient> sent_to_;  ///< live wait: sent forwards' recipients
};

}  // namespace usar::bridge
