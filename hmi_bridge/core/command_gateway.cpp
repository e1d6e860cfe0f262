#include "hmi_bridge/core/command_gateway.h"

#include <iterator>
#include <type_traits>
#include <utility>

#include "common/core/overloaded.h"

namespace usar::bridge {
namespace {

Reply malformed_reply(const CommandHeader& h, std::string reason) {
  Reply r;
  r.command_id = h.command_id;
  r.operator_id = h.operator_id;
  r.robot_id = h.robot_id;
  r.command_kind = "malformed";
  r.reason = std::move(reason);
  return r;
}

}  // namespace

CommandGateway::CommandGateway(const Options& o)
    : options_(o),
      tracker_(o.reply_timeout_s, o.command_ids, o.verdicts_per_operator, o.live_reply_wait_s),
      counter_(o.lockstep ? std::nullopt : std::optional<double>(o.joystick_idle_s)) {}

const std::string& CommandGateway::selected_by(const std::string& operator_id) const {
  auto it = selected_by_operator_.find(operator_id);
  return it != selected_by_operator_.end() ? it->second : controlled_robot_;
}

GatewayActions CommandGateway::handle(const OperatorCommand& c, std::uint64_t ws_client,
                                      const FleetKnowledge& knowledge, VictimRegistry& registry,
                                      SimTime decision_time, Clock::time_point now) {
  GatewayActions out;
  const CommandHeader& h = header(c);
  if (resent(c, ws_client, now, out)) return out;
  if (const std::string why = validate(c, knowledge, options_.limits); !why.empty()) {
    finish(reject(c, why), ws_client, now, out);
    return out;
  }
  if (ws_client != 0) ws_origin_[{h.operator_id, h.command_id}] = ws_client;
  if (const auto* label = std::get_if<LabelCommand>(&c)) {
    if (auto err = registry.label(label->victim_id, label->label, h.operator_id, decision_time)) {
      finish(reject(c, *err), ws_client, now, out);
      return out;
    }
    out.emplace_back(PublishVictimAction{label->victim_id});
    if (options_.lockstep) out.emplace_back(PublishRegistryProgressAction{});
    finish(accept(c), ws_client, now, out);
  } else if (std::holds_alternative<SelectCommand>(c)) {
    selected_by_operator_[h.operator_id] = h.robot_id;
    controlled_robot_ = h.robot_id;
    finish(accept(c, "controlling " + h.robot_id), ws_client, now, out);
  } else {
    forward(c, now, out, knowledge);
  }
  return out;
}

// The command ids as idempotency keys (docs/operator-api.md, "Command ids").
bool CommandGateway::resent(const OperatorCommand& c, std::uint64_t ws_client, Clock::time_point now,
                            GatewayActions& out) {
  const CommandHeader& h = header(c);
  const CommandLedger::Admission seen = tracker_.ledger().admit(h, command_digest(c));
  const std::string id = "command id '" + h.command_id + "'";
  switch (seen.seen) {
    case CommandLedger::Seen::kNew:
      return false;
    case CommandLedger::Seen::kOtherCommand:
      finish(reject(c, "duplicate " + id + " from operator '" + h.operator_id +
                           "': it names another command; each command needs a new id"),
             ws_client, now, out, false);
      return true;
    case CommandLedger::Seen::kPending:
      // Answered by the replayed verdict once it comes (finish()).
      resent_while_pending_[{h.operator_id, h.command_id}].push_back(ws_client);
      return true;
    case CommandLedger::Seen::kAnswered:
      replay(as_replay(*seen.verdict), ws_client, out);
      return true;
    case CommandLedger::Seen::kVerdictForgotten:
      replay(reject(c, std::string(kReplayPrefix) + id + " was answered before and is not applied again; its verdict is " +
                           "no longer kept (the bridge keeps each operator's newest " +
                           std::to_string(tracker_.ledger().verdicts_per_operator()) + ")"),
             ws_client, out);
      return true;
    case CommandLedger::Seen::kUnanswered: {
      // The command's only verdict: what the bridge knows, counted as a rejection, kept for re-sends.
      const std::string who = kind_of(c) == CommandKind::kAlert ? std::string("the intervention service")
                              : h.robot_id == "*"                ? std::string("every robot")
                                                                 : h.robot_id;
      finish(reject(c, "the bridge restarted before " + who + " answered " + id +
                           "; the command may have been applied (check before sending it again under a new id)"),
             ws_client, now, out);
      return true;
    }
  }
  return false;
}

// A command that waits for its verdict: registered with the tracker, then forwarded.
void CommandGateway::forward(const OperatorCommand& c, Clock::time_point now, GatewayActions& out,
                             const FleetKnowledge& knowledge) {
  if (const auto* estop = std::get_if<EstopCommand>(&c); estop != nullptr && estop->h.robot_id == "*") {
    std::vector<std::pair<std::string, std::string>> members;
    for (const auto& [id, r] : knowledge.robots()) members.emplace_back(estop->h.command_id + "@" + id, id);
    tracker_.forward_group(c, members, now);
    for (const auto& [mid, robot] : members) {
      EstopCommand member = *estop;
      member.h.command_id = mid;
      member.h.robot_id = robot;
      route(Route::kEstop, member, out);
    }
    return;
  }
  tracker_.forward(c, now);
  std::visit(
      [&](const auto& cmd) {
        using T = std::decay_t<decltype(cmd)>;
        if constexpr (std::is_same_v<T, JoystickCommand>) route(Route::kJoystick, c, out);
        if constexpr (std::is_same_v<T, WaypointCommand>) route(Route::kWaypoints, c, out);
        if constexpr (std::is_same_v<T, BehaviourCommand>) route(Route::kBehaviour, c, out);
        if constexpr (std::is_same_v<T, ModeCommand>) route(Route::kMode, c, out);
        if constexpr (std::is_same_v<T, EstopCommand>) route(Route::kEstop, c, out);
        if constexpr (std::is_same_v<T, AlertCommand>) route(Route::kIntervention, c, out);
      },
      c);
}

// A sample written before the controller's reader matched the bridge's writer would be lost:
// held until the route is up (docs/operator-api.md, "After a controller starts").
void CommandGateway::route(Route r, const OperatorCommand& c, GatewayActions& out) {
  if (options_.hold_until_route_up && routes_.state(r, header(c).robot_id) != RouteGate::State::kUp) {
    routes_.hold(r, c);
    return;
  }
  send(r, c, out);
}

void CommandGateway::send(Route r, OperatorCommand c, GatewayActions& out) {
  if (options_.live_reply_wait_s > options_.reply_timeout_s) {
    const CommandHeader& h = header(c);
    sent_to_[{h.operator_id, h.command_id}] = routes_.recipient(r, h.robot_id);
  }
  out.emplace_back(ForwardAction{r, std::move(c)});
}

void CommandGateway::released(std::vector<std::pair<Route, OperatorCommand>> forwards, GatewayActions& out) {
  for (auto& [r, c] : forwards) send(r, std::move(c), out);
}

void CommandGateway::supervisor_says(const std::string& role, const std::vector<std::string>& robots, bool running) {
  // Running: a forward held for its reader is waited for; a sent one's recipient is unchanged (a
  // restarted process answers from a new participant: its new status, its new reader).
  if (role == "controller")
    for (const auto& r : robots) {
      if (running)
        routes_.controller_running(r);
      else
        routes_.controller_down(r);
    }
  if (role == "intervention" && !running) routes_.intervention_down();
}

GatewayActions CommandGateway::status_from(const std::string& robot, const ParticipantKey& p) {
  GatewayActions out;
  released(routes_.status_from(robot, p), out);
  return out;
}

GatewayActions CommandGateway::reader_changed(Route r, const ParticipantKey& p, bool matched) {
  GatewayActions out;
  released(routes_.reader_changed(r, p, matched), out);
  return out;
}

GatewayActions CommandGateway::malformed(const CommandHeader& h, const std::string& why, Clock::time_point now) {
  GatewayActions out;
  finish(malformed_reply(h, "malformed command: " + why), 0, now, out, false);
  return out;
}

GatewayActions CommandGateway::handle(const IntakeItem& item, const FleetKnowledge& knowledge,
                                      VictimRegistry& registry, SimTime decision_time, Clock::time_point now) {
  if (item.refusal) {
    // Refused before any check: no id kept, no state left behind; one reply.
    GatewayActions out;
    const Reply r = std::visit(Overloaded{[&](const OperatorCommand& c) { return reject(c, *item.refusal); },
                                          [&](const MalformedCommand& m) { return malformed_reply(m.h, *item.refusal); }},
                               item.message);
    finish(r, item.ws_client, now, out, false);
    return out;
  }
  return std::visit(Overloaded{[&](const OperatorCommand& c) {
                                 return handle(c, item.ws_client, knowledge, registry, decision_time, now);
                               },
                               [&](const MalformedCommand& m) { return malformed(m.h, m.why, now); }},
                    item.message);
}

void CommandGateway::refused_silently(const std::map<std::string, std::uint64_t>& by_operator) {
  for (const auto& [op, n] : by_operator)
    for (std::uint64_t i = 0; i < n; ++i) counter_.rejected(op);
}

GatewayActions CommandGateway::verdict(const Reply& v, Clock::time_point now) {
  GatewayActions out;
  sent_to_.erase({v.operator_id, v.command_id});
  if (auto r = tracker_.complete(v)) finish(*r, 0, now, out);
  return out;
}

GatewayActions CommandGateway::expire(Clock::time_point now) {
  GatewayActions out;
  const auto held = [this](const CommandLedger::Key& k) { return routes_.drop(k); };
  // A sent forward: its recipient still reachable; a held one: its controller starting (the
  // supervisor says it runs), so its reader's match is waited for like a verdict.
  const auto alive = [this](const CommandLedger::Key& k) {
    const auto it = sent_to_.find(k);
    return it != sent_to_.end() ? routes_.reaches(it->second) : routes_.held_for_running(k);
  };
  for (const Reply& r : tracker_.expire(now, held, alive)) finish(r, 0, now, out);
  for (auto it = sent_to_.begin(); it != sent_to_.end();)
    it = tracker_.waiting(it->first) ? std::next(it) : sent_to_.erase(it);
  return out;
}

// The single place a reply is decided: its client, its count.
void CommandGateway::finish(const Reply& r, std::uint64_t ws_client, Clock::time_point now, GatewayActions& out,
                            bool verdict) {
  if (verdict) tracker_.ledger().answer(r);
  const auto key = std::make_pair(r.operator_id, r.command_id);
  if (ws_client == 0) {
    if (auto it = ws_origin_.find(key); it != ws_origin_.end()) ws_client = it->second;
  }
  ws_origin_.erase(key);
  if (r.accepted) {
    if (r.interaction == "joystick" || r.interaction == "joystick_release")
      counter_.joystick(r.operator_id, r.robot_id, r.interaction == "joystick_release", now);
    else
      counter_.count(r.operator_id, r.robot_id, r.interaction);
  } else {
    counter_.rejected(r.operator_id);
  }
  ReplyAction a{r, ws_client, options_.lockstep, {}};
  if (options_.lockstep) a.counts = counter_.snapshot();
  out.emplace_back(std::move(a));
  if (!verdict) return;
  if (auto it = resent_while_pending_.find(key); it != resent_while_pending_.end()) {
    const std::vector<std::uint64_t> clients = std::move(it->second);
    resent_while_pending_.erase(it);
    for (std::uint64_t client : clients) replay(as_replay(r), client, out);
  }
}

void CommandGateway::replay(const Reply& r, std::uint64_t ws_client, GatewayActions& out) {
  ++replays_;
  ReplyAction a{r, ws_client, options_.lockstep, {}};
  if (options_.lockstep) a.counts = counter_.snapshot();
  out.emplace_back(std::move(a));
}

}  // namespace usar::bridge
