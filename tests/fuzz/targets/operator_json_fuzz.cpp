// JSON operator commands (hmi_bridge/core/json_commands.cpp): what a WebSocket client
// publishes on an operator topic with encoding "json", a Teleop panel's Twist or a 3D
// panel's goal pose, then the bridge's validation and routing (CommandGateway) of what
// parsed. The input's first line names the parser: a command kind (select, joystick,
// waypoint, behaviour, mode, estop, label, alert), "twist" or "goal_pose"; the rest is the JSON.
#include <cstddef>
#include <cstdint>
#include <variant>

#include "hmi_bridge/core/json_commands.h"
#include "tests/fuzz/targets/fleet_fixture.h"
#include "tests/fuzz/targets/fuzz_input.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  using namespace usar::bridge;
  const auto [name, json] = usar::fuzz::first_line(usar::fuzz::as_text(data, size));
  JsonCommand parsed = JsonCommandError{"no parser named"};
  if (const auto kind = usar::fuzz::kind_named(name)) {
    parsed = parse_operator_json(*kind, json);
    if (const auto* c = std::get_if<OperatorCommand>(&parsed))
      usar::fuzz::require(kind_of(*c) == *kind, "parse_operator_json returned another kind");
  } else if (name == "twist") {
    parsed = parse_twist_json(json, {"fuzz-1", "fuzz", "robot_1"}, 0.5, 1.75);
  } else if (name == "goal_pose") {
    parsed = parse_goal_pose_json(json, {"fuzz-1", "fuzz", "robot_1"});
  } else {
    return -1;  // not a corpus input: do not keep it
  }
  if (const auto* c = std::get_if<OperatorCommand>(&parsed)) {
    usar::fuzz::FleetFixture fleet;
    fleet.handle(*c);
  }
  return 0;
}
