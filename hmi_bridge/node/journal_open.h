#pragma once

#include <memory>

#include "hmi_bridge/core/bridge_journal.h"
#include "hmi_bridge/core/command_gateway.h"
#include "hmi_bridge/core/victim_registry.h"
#include "system/profile/profile.h"

namespace usar::bridge {

/// Opens the bridge's journal (`hmi.journal_path`) for the folder's mission
/// on this world (common/journal/mission.h): a journal of another mission is
/// set aside, victims of robots not in the world are dropped, the rest is
/// restored into `gateway` (command ids, interaction counts) and `registry`,
/// and a damaged journal is compacted. Logs what it restored. Null if the
/// path is empty. Throws std::runtime_error if the file cannot be opened.
std::unique_ptr<BridgeJournal> open_bridge_journal(const Profile& profile, CommandGateway& gateway,
                                                   VictimRegistry& registry);

}  // namespace usar::bridge
