// Foxglove WebSocket protocol frames from a client (hmi_bridge/core/foxglove/protocol.cpp
// and what the bridge does with a clientPublish, hmi_bridge/node/client_commands.cpp): one
// connection's frames in order, applied to one Session as the server's I/O thread does
// (hmi_bridge/server/ws_server.cpp). The input is frames separated by "\n--frame--\n"; a
// frame whose first byte is below 0x20 is a binary frame (0x01: client message data),
// others are text (JSON ops: subscribe, unsubscribe, advertise, unadvertise, ...). A client
// message on an advertised channel is gated, classified by topic and decoded (JSON or CDR)
// like the bridge's; what decodes is validated and routed by the command gateway.
#include <cstddef>
#include <cstdint>
#include <set>
#include <string>
#include <variant>
#include <vector>

#include "hmi_bridge/convert/bridge_convert.h"
#include "hmi_bridge/core/client_topics.h"
#include "hmi_bridge/core/foxglove/protocol.h"
#include "hmi_bridge/core/json_commands.h"
#include "tests/fuzz/targets/fleet_fixture.h"
#include "tests/fuzz/targets/fuzz_input.h"

namespace {

using namespace usar::bridge;

// The decoding step of ClientCommands::on_message, for a fuzzed client message.
void client_message(const foxglove::ClientChannel& ch, std::string_view payload, usar::fuzz::FleetFixture& fleet) {
  if (oversized_message(ch.topic, payload.size(), ValidationLimits{}.max_command_bytes)) return;
  const ClientTopic topic = classify_client_topic(ch.topic, ch.encoding);
  JsonCommand parsed = JsonCommandError{"refused topic"};
  if (const auto* t = std::get_if<OperatorTopic>(&topic)) {
    parsed = ch.encoding == "json" ? parse_operator_json(t->kind, payload) : parse_operator_cdr(t->kind, payload);
  } else if (const auto* tw = std::get_if<TwistTopic>(&topic)) {
    parsed = parse_twist_json(payload, {"fox-1", "foxglove-1", tw->robot}, 0.5, 1.75);
  } else if (std::holds_alternative<GoalPoseTopic>(topic)) {
    parsed = parse_goal_pose_json(payload, {"fox-2", "foxglove-1", fleet.gateway.selected_by("foxglove-1")});
  }
  if (const auto* c = std::get_if<OperatorCommand>(&parsed)) fleet.handle(*c);
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::set<std::uint32_t> known_channels = {1, 2, 3};
  const std::vector<std::string> encodings = {"json", "cdr"};
  foxglove::Session session;
  usar::fuzz::FleetFixture fleet;
  for (const auto frame : usar::fuzz::split(usar::fuzz::as_text(data, size), "\n--frame--\n")) {
    if (!frame.empty() && static_cast<unsigned char>(frame[0]) < 0x20) {
      const auto parsed = foxglove::parse_client_binary(frame);
      const auto* msg = std::get_if<foxglove::ClientData>(&parsed);
      if (msg == nullptr) continue;
      if (const auto ch = session.client_channel(msg->channel_id)) client_message(*ch, msg->payload, fleet);
    } else {
      std::vector<std::pair<std::uint32_t, std::uint32_t>> added;
      (void)session.on_text(frame, known_channels, encodings, &added);
      for (const auto& [sub, ch] : added)
        usar::fuzz::require(known_channels.count(ch) == 1, "subscribed to an unknown channel");
    }
  }
  (void)session.subscription_count();
  return 0;
}
