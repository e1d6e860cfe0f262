#pragma once

#include <atomic>
#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/core/args.h"
#include "system/profile/profile.h"

namespace usar::node {

/// Command line shared by every service:
///   --profile NAME|PATH   (default: default)
///   --set key=value       profile override, repeatable
///   --domain N            DDS domain (same as --set dds.domain=N)
///   --robots a,b,c        robots this process hosts (controllers)
///   --duration S          stop after S wall seconds (0 = until a signal)
///   --help
struct Args {
  std::string profile = "default";
  std::vector<std::string> overrides;
  std::vector<std::string> robots;
  double duration_s = 0.0;
  std::vector<std::string> positional;
};

/// Registers the shared flags on `parser`, filling `args` (for a program
/// with flags of its own).
void add_service_flags(cli::ArgParser& parser, Args& args);

/// Parses the shared flags, other arguments into `positional`; `usage` is the
/// synopsis. Prints the usage and exits 0 on --help; throws cli::UsageError (a
/// std::invalid_argument) naming a bad flag and what is allowed.
Args parse_args(int argc, char** argv, const std::string& usage);

/// Loads the profile the arguments name, with their overrides.
Profile load(const Args& args);

/// SIGINT / SIGTERM set a flag instead of killing the process; then unblocks them in the calling
/// thread (call it from main()), so one that arrived while they were blocked is taken now.
void install_signal_handlers();
bool shutdown_requested();
/// Sleeps until shutdown is requested or `seconds` pass (<= 0: until shutdown);
/// true if shutdown was requested.
bool wait_for_shutdown(double seconds);
/// Requests shutdown from inside the process (e.g. a fatal node error).
void request_shutdown();
/// The exit code of a service that asked to be restarted (EX_TEMPFAIL): the launcher restarts
/// every service that ends; this one says it ended on purpose.
inline constexpr int kRestartExitCode = 75;
/// Logs `why` as an error of `component` and shuts the process down as SIGTERM would; run() then
/// returns kRestartExitCode. Safe from any thread.
void request_restart(const char* component, const std::string& why);
/// Whether request_restart() was called.
bool restart_requested();

/// The loop condition every node shares: false once `stopping` is set, a
/// shutdown was requested, or `max_wall_s` (> 0) has passed since `start`.
bool keep_running(const std::atomic<bool>& stopping, std::chrono::steady_clock::time_point start, double max_wall_s);

/// Runs `body`, turning exceptions into one clear line on stderr and exit code 1
/// (configuration errors: 2); kRestartExitCode after request_restart().
int run(const char* component, const std::function<int()>& body);

}  // namespace usar::node
