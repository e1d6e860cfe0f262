#pragma once

#include <string>
#include <vector>

#include "hmi_bridge/core/command_gateway.h"

namespace usar::bridge::testing {

/// The participant of the controller the core tests' robots run on.
inline constexpr ParticipantKey kController{{0xc0, 0x17, 0x01, 0, 0, 0, 0, 0, 0, 0, 0, 1}};

/// Every controller-command route to `robots` up, as the node reports it once a controller runs:
/// their status from kController and its reader matched on every route.
inline void routes_up(CommandGateway& g, const std::vector<std::string>& robots) {
  for (const auto& r : robots) g.status_from(r, kController);
  for (Route route : {Route::kJoystick, Route::kWaypoints, Route::kBehaviour, Route::kMode, Route::kEstop})
    g.reader_changed(route, kController, true);
}

}  // namespace usar::bridge::testing
