#pragma once

#include <chrono>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "common/core/args.h"
#include "common/process/child_process.h"

namespace usar::bench {

/// One service a bench starts: a program of build/bin, its arguments, where it runs and logs.
struct Service {
  std::string program;             ///< "usar_sim", "usar_bridge", ...: from build_dir()/bin (a path with '/': as is)
  std::vector<std::string> args;   ///< its arguments (profile_args() for a service on a profile)
  std::filesystem::path run_dir;   ///< its working directory (fresh_run_dir()); empty: this process's
  std::string log;                 ///< its stdout and stderr, into this file; empty: this process's
  std::chrono::milliseconds stop_grace{5000};  ///< SIGTERM -> SIGKILL when it is stopped
  std::vector<std::string> env = {};           ///< "KEY=VALUE" set on top of this process's environment
};

/// Whether `program` (a name or a path: its file name counts) is one of this project's programs
/// that unblock SIGTERM and SIGINT once their handlers are installed (node::install_signal_handlers()):
/// those start with the two blocked (ChildOptions::block_stop_signals), so a stop sent before
/// their handlers exist waits for them instead of killing them. Any other program (cyclone_peer,
/// the Node programs usar_record and usar_replay, a shell, ddsperf) never unblocks them: false.
bool unblocks_stop_signals(const std::string& program);

/// The child options that start `s`: argv[0] `bin`/program (a program with a '/' as is; `bin`
/// empty: the bare name, searched in PATH), then its arguments; the stop signals blocked where
/// the program unblocks them (unblocks_stop_signals()).
process::ChildOptions service_options(const Service& s, const std::filesystem::path& bin);

/// Starts `s` from build_dir()/bin. Throws std::runtime_error naming the program if it cannot.
process::ChildProcess start_service(const Service& s);

/// "--profile PROFILE --set dds.domain=DOMAIN" and "--set S" for each of `sets`: a service's
/// arguments on that profile and domain.
std::vector<std::string> profile_args(const std::string& profile, int domain, const std::vector<std::string>& sets = {});

/// The flags of every bench that starts services: --domain D and --set key=value (repeated).
struct ServiceFlags {
  int domain = -1;                ///< --domain; < 0: USAR_DOMAIN, else the bench's default (domain())
  std::vector<std::string> sets;  ///< --set: profile overrides for the services
  /// The domain to use: --domain, else USAR_DOMAIN, else `fallback`.
  int resolved_domain(int fallback) const;
};

/// Adds --domain (default: USAR_DOMAIN, else `default_domain`) and --set (`set_help` says for
/// which services) to `parser`, into `flags`.
void add_service_flags(cli::ArgParser& parser, ServiceFlags& flags, int default_domain, const std::string& set_help);

/// Parses `argv` with `parser`, then runs `check` (which throws cli::UsageError for values out of
/// range). Nothing to go on; else the exit code: 0 after --help, 2 after a usage error (its
/// message printed to stderr).
std::optional<int> parse_or_exit(const cli::ArgParser& parser, int argc, const char* const* argv,
                                 const std::function<void()>& check = {});

}  // namespace usar::bench
