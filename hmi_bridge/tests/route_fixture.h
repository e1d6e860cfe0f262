#pragma once

#include <string>
#include <variant>
#include <vector>

#include "hmi_bridge/core/command_gateway.h"

namespace usar::bridge::testing {

/// The participant of the controller the core tests' robots run on.
inline constexpr ParticipantKey kController{{0xc0, 0x17, 0x01, 0, 0, 0, 0, 0, 0, 0, 0, 1}};

/// The `n`th participant of a route test (a controller, a restarted one, a recorder).
inline ParticipantKey participant(std::uint8_t n) { return ParticipantKey{{0xab, n, 0, 0, 0, 0, 0, 0, 0, 0, 0, n}}; }

/// A mode command `id` of operator "op" to `robot`: forwarded on Route::kMode.
inline ModeCommand mode(const std::string& id, const std::string& robot = "robot_2") {
  return ModeCommand{{id, "op", robot}, ModeAction::kSetWeight, controller::Mode::kWeighted, 0.5, false};
}

/// The replies among a gateway's actions, in order.
inline std::vector<ReplyAction> replies(const GatewayActions& a) {
  std::vector<ReplyAction> out;
  for (const auto& x : a)
    if (const auto* r = std::get_if<ReplyAction>(&x)) out.push_back(*r);
  return out;
}

/// The forwards among a gateway's actions, in order.
inline std::vector<ForwardAction> forwards(const GatewayActions& a) {
  std::vector<ForwardAction> out;
  for (const auto& x : a)
    if (const auto* f = std::get_if<ForwardAction>(&x)) out.push_back(*f);
  return out;
}

/// A controller's verdict on command `id` of operator "op" to `robot`.
inline Reply verdict(const std::string& id, bool ok, const std::string& robot = "robot_1",
                     const std::string& why = {}) {
  Reply r;
  r.command_id = id;
  r.operator_id = "op";
  r.robot_id = robot;
  r.accepted = ok;
  r.reason = why;
  return r;
}

/// Every controller-command route to `robots` up, as the node reports it once a controller runs:
/// their status from kController and its reader matched on every route.
inline void routes_up(CommandGateway& g, const std::vector<std::string>& robots) {
  for (const auto& r : robots) g.status_from(r, kController);
  for (Route route : {Route::kJoystick, Route::kWaypoints, Route::kBehaviour, Route::kMode, Route::kEstop})
    g.reader_changed(route, kController, true);
}

}  // namespace usar::bridge::testing
