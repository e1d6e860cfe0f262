// CDR decoding of every operator IDL type (idl/usar_msgs/operator.idl) through the
// generated type support, as the bridge's readers and its clientPublish path with encoding
// "cdr" (parse_operator_cdr, hmi_bridge/convert/bridge_convert.cpp) see it. The first byte
// chooses the type (modulo the number of types), the rest is the CDR payload. Commands go on
// through the bridge's conversion, validation and routing; every type that decodes is
// encoded again and must decode to the same message.
#include <usar_idl/operatorPubSubTypes.h>

#include <cstddef>
#include <cstdint>
#include <string>
#include <variant>

#include "hmi_bridge/convert/bridge_convert.h"
#include "tests/fuzz/targets/cdr_codec.h"
#include "tests/fuzz/targets/fleet_fixture.h"
#include "tests/fuzz/targets/fuzz_input.h"

namespace {

namespace msg = usar_msgs::msg::dds_;
using usar::bridge::CommandKind;

template <class PubSub, class Msg>
void round_trip(std::string_view bytes) {
  const auto m = usar::fuzz::cdr_decode<PubSub, Msg>(bytes);
  if (!m) return;
  const std::string again = usar::fuzz::cdr_encode<PubSub, Msg>(*m);
  usar::fuzz::require(!again.empty(), "a decoded message does not encode");
  // Bytes, not operator==: a NaN field is equal to itself only as bytes.
  const auto back = usar::fuzz::cdr_decode<PubSub, Msg>(again);
  usar::fuzz::require(back.has_value() && usar::fuzz::cdr_encode<PubSub, Msg>(*back) == again,
                      "encode(decode(x)) does not decode to the same message");
}

void command(CommandKind kind, std::string_view bytes) {
  const usar::bridge::JsonCommand c = usar::bridge::parse_operator_cdr(kind, bytes);
  if (const auto* cmd = std::get_if<usar::bridge::OperatorCommand>(&c)) {
    usar::fuzz::require(usar::bridge::kind_of(*cmd) == kind, "parse_operator_cdr returned another kind");
    usar::fuzz::FleetFixture fleet;
    fleet.handle(*cmd);
  }
}

}  // namespace

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size == 0) return 0;
  const std::string_view b = usar::fuzz::as_text(data + 1, size - 1);
  switch (data[0] % 11) {
    case 0:
      command(CommandKind::kSelect, b);
      round_trip<msg::SelectRobot_PubSubType, msg::SelectRobot_>(b);
      break;
    case 1:
      command(CommandKind::kJoystick, b);
      round_trip<msg::JoystickCommand_PubSubType, msg::JoystickCommand_>(b);
      break;
    case 2:
      command(CommandKind::kWaypoints, b);
      round_trip<msg::WaypointCommand_PubSubType, msg::WaypointCommand_>(b);
      break;
    case 3:
      command(CommandKind::kBehaviour, b);
      round_trip<msg::BehaviourCommand_PubSubType, msg::BehaviourCommand_>(b);
      break;
    case 4:
      command(CommandKind::kMode, b);
      round_trip<msg::ModeCommand_PubSubType, msg::ModeCommand_>(b);
      break;
    case 5:
      command(CommandKind::kEstop, b);
      round_trip<msg::EmergencyStop_PubSubType, msg::EmergencyStop_>(b);
      break;
    case 6:
      command(CommandKind::kLabel, b);
      round_trip<msg::VictimLabelCommand_PubSubType, msg::VictimLabelCommand_>(b);
      break;
    case 7:
      command(CommandKind::kAlert, b);
      round_trip<msg::AlertCommand_PubSubType, msg::AlertCommand_>(b);
      break;
    case 8:
      if (const auto m = usar::fuzz::cdr_decode<msg::CommandReply_PubSubType, msg::CommandReply_>(b))
        (void)usar::bridge::from_msg(*m);
      round_trip<msg::CommandReply_PubSubType, msg::CommandReply_>(b);
      break;
    case 9:
      round_trip<msg::InteractionCount_PubSubType, msg::InteractionCount_>(b);
      break;
    default:
      round_trip<msg::InteractionCounts_PubSubType, msg::InteractionCounts_>(b);
      break;
  }
  return 0;
}
