#pragma once

#include <array>
#include <optional>
#include <string_view>

#include "common/core/geometry.h"
#include "common/core/sim_time.h"
#include "hmi_bridge/core/command_gateway.h"
#include "hmi_bridge/core/commands.h"
#include "hmi_bridge/core/fleet_knowledge.h"
#include "hmi_bridge/core/victim_registry.h"
#include "hmi_bridge/tests/route_fixture.h"

// A small fleet the bridge's command gateway validates fuzzed commands against (as in
// hmi_bridge/tests/command_gateway_test.cpp): robot_1 with behaviour explore, robot_2,
// a 20 x 20 m arena, open alert 7, victim 1.
namespace usar::fuzz {

struct FleetFixture {
  FleetFixture() : gateway(bridge::CommandGateway::Options{}), registry(0.5) {
    bridge::RobotKnowledge r1;
    r1.robot_id = "robot_1";
    r1.has_behaviours = true;
    r1.active_behaviour = "explore";
    r1.behaviours = {{"explore", {{"avoid", "avoid_obstacles"}}}};
    r1.schema_types = {{"avoid_obstacles", {ParamSpec{"gain", 1.0, 0.0, 100.0, "", "", false}}}};
    knowledge.set_behaviours(r1);
    knowledge.robot_seen("robot_2");
    knowledge.set_arena(20, 20);
    knowledge.set_alert({7, "robot_1", true, false, ""});
    registry.on_candidates("robot_1", {{Vec2(5, 5), VictimLabel::kUnknown}}, SimTime::from_seconds(1));
    knowledge.set_victim({1, VictimLabel::kUnknown});
    bridge::testing::routes_up(gateway, {"robot_1", "robot_2"});
  }

  /// Validates and routes `c` as a command from WebSocket client 1; every command gets a reply.
  void handle(const bridge::OperatorCommand& c) {
    (void)bridge::validate(c, knowledge, bridge::ValidationLimits{});
    (void)bridge::approximate_size(c);
    (void)bridge::interaction_kind(c);
    const auto now = bridge::CommandGateway::Clock::now();
    (void)gateway.handle(c, 1, knowledge, registry, SimTime::from_seconds(3), now);
    (void)gateway.expire(now + std::chrono::seconds(10));
  }

  bridge::CommandGateway gateway;
  bridge::FleetKnowledge knowledge;
  bridge::VictimRegistry registry;
};

/// The command kind named by its stable name (kind_name(): select, joystick, waypoint, ...).
inline std::optional<bridge::CommandKind> kind_named(std::string_view name) {
  using bridge::CommandKind;
  for (const CommandKind k : {CommandKind::kSelect, CommandKind::kJoystick, CommandKind::kWaypoints,
                              CommandKind::kBehaviour, CommandKind::kMode, CommandKind::kEstop, CommandKind::kLabel,
                              CommandKind::kAlert})
    if (name == bridge::kind_name(k)) return k;
  return std::nullopt;
}

}  // namespace usar::fuzz
