#include "hmi_bridge/node/client_commands.h"

#include <optional>
#include <string>

#include "common/core/overloaded.h"
#include "hmi_bridge/convert/bridge_convert.h"
#include "hmi_bridge/core/client_topics.h"
#include "hmi_bridge/core/operator_auth.h"

namespace usar::bridge {

void ClientCommands::on_message(std::uint64_t client, const foxglove::ClientChannel& ch, std::string_view payload) {
  // Whom the connection authenticated as is the operator of everything it sends.
  const std::optional<std::string> who = console_.operator_of(client);
  if (const auto why = oversized_message(ch.topic, payload.size(), commands_.max_command_bytes())) {
    refuse(client, *why);
    return;
  }
  const ClientTopic topic = classify_client_topic(ch.topic, ch.encoding);
  if (const auto* r = std::get_if<RefusedTopic>(&topic); r != nullptr && !r->counted) {
    console_.send_status(client, foxglove::StatusLevel::kWarning, r->status);  // a wrong encoding: not counted
    return;
  }
  // A JSON message off the operator topics (a standard panel's) gets a command id, numbered
  // also when it is then refused.
  const std::string op = who ? *who : "foxglove-" + std::to_string(client);
  const std::string cid = std::holds_alternative<OperatorTopic>(topic)
                              ? std::string()
                              : op + "-" + std::to_string(commands_.next_command_number());
  const JsonCommand parsed = std::visit(
      Overloaded{[&](const OperatorTopic& t) {
                   return ch.encoding == "json" ? parse_operator_json(t.kind, payload)
                                                : parse_operator_cdr(t.kind, payload);
                 },
                 [&](const TwistTopic& t) {
                   return parse_twist_json(payload, {cid, op, t.robot}, profile_.sim.robot.max_linear,
                                           profile_.sim.robot.max_angular);
                 },
                 [&](const GoalPoseTopic&) { return parse_goal_pose_json(payload, {cid, op, commands_.selected_by(op)}); },
                 [&](const RefusedTopic& r) -> JsonCommand { return JsonCommandError{r.status}; }},
      topic);
  if (const auto* err = std::get_if<JsonCommandError>(&parsed)) {
    // A topic that takes no messages says so itself; a message that did not parse gets the topic.
    refuse(client, std::holds_alternative<RefusedTopic>(topic) ? err->reason
                                                              : "message on '" + ch.topic + "' refused: " + err->reason);
    return;
  }
  OperatorCommand command = std::get<OperatorCommand>(parsed);
  if (who) {
    const OperatorIdentity identity{*who};
    if (auto why = claimed_operator_refusal(identity, header(command).operator_id)) {
      refuse(client, "message on '" + ch.topic + "' refused: " + *why);
      return;
    }
    std::visit([&](auto& c) { c.h.operator_id = identity.operator_id; }, command);
  }
  commands_.handle(command, client);
}

void ClientCommands::refuse(std::uint64_t client, const std::string& status) {
  console_.send_status(client, foxglove::StatusLevel::kWarning, status);
  const auto who = console_.operator_of(client);
  commands_.refuse_message(who ? *who : "ws-" + std::to_string(client));
}

}  // namespace usar::bridge
