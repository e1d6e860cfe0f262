#pragma once

#include <cstdint>
#include <string_view>

#include "hmi_bridge/core/foxglove/protocol.h"
#include "hmi_bridge/core/json_commands.h"
#include "hmi_bridge/node/command_path.h"
#include "hmi_bridge/node/console_server.h"
#include "system/profile/profile.h"

namespace usar::bridge {

/// WebSocket clients' messages (the I/O thread): gated by topic and size (client_topics.h),
/// decoded from JSON or CDR, and handed to the CommandPath; what is refused gets a status
/// message to the client. No state and no lock of its own.
class ClientCommands {
 public:
  ClientCommands(const Profile& profile, CommandPath& commands, ConsoleServer& console)
      : profile_(profile), commands_(commands), console_(console) {}

  /// A client message on client channel `ch`.
  void on_message(std::uint64_t client, const foxglove::ClientChannel& ch, std::string_view payload);

 private:
  void refuse(std::uint64_t client, const std::string& status);

  const Profile& profile_;
  CommandPath& commands_;
  ConsoleServer& console_;
};

}  // namespace usar::bridge
