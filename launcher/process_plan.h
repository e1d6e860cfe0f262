#pragma once

#include <string>
#include <vector>

#include "system/profile/profile.h"

namespace usar::launch {

/// One process the launcher starts.
struct ProcessSpec {
  std::string name;               ///< log prefix, e.g. "sim", "robot_1", "ctl_1-4"
  std::string program;            ///< executable name in the bin folder
  std::vector<std::string> args;  ///< arguments after the program
  std::vector<std::string> robots = {};  ///< a controller process's robots (for its status lines)
  /// Where it reports the peer of a stalled handshake before exiting to be restarted
  /// (dds.security.handshake_report, under launch.run_dir); empty: it does not (no stall restarts, the sim).
  std::string handshake_report = {};
};

/// Whether the services write handshake reports: usar_launch reads them (it bounds the stall
/// restarts per service and peer); the compose stack does not (Docker restarts its containers).
enum class HandshakeReports { kWritten, kNone };

/// The processes a profile runs, in start order: sim, controllers (grouped by
/// controller.robots_per_process), intervention, hmi_bridge. `profile_path`
/// and `overrides` are passed to every process so all load the same profile. With DDS
/// Security on, each also gets its identity: sim, controller_K (K = 1.. in start order),
/// intervention, bridge; and, with stall restarts (launch.restart.handshake_timeout_s), every
/// service but the sim its handshake report `<launch.run_dir>/<name>.handshake_stall`, unless
/// `reports` is kNone.
std::vector<ProcessSpec> plan_processes(const Profile& p, const std::string& profile_path,
                                        const std::vector<std::string>& overrides,
                                        HandshakeReports reports = HandshakeReports::kWritten);

}  // namespace usar::launch
