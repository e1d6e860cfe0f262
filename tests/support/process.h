#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <string>
#include <vector>

#include "common/process/child_process.h"

namespace usar::testing {

/// A child process for multi-process tests (RAII: killed when destroyed).
/// Its stdout and stderr go to <build>/tests/logs/<name>.log, which failing
/// tests print so the reason is visible in ctest's output.
class Process {
 public:
  /// Starts `program` (a name in <build>/bin, or a path) with `args`; one of ours that unblocks
  /// SIGTERM and SIGINT once its handlers exist starts with them blocked
  /// (bench::unblocks_stop_signals()), so a stop at once after the start stops it cleanly.
  Process(std::string name, const std::string& program, const std::vector<std::string>& args,
          const std::vector<std::string>& extra_env = {});
  ~Process();
  Process(const Process&) = delete;
  Process& operator=(const Process&) = delete;

  pid_t pid() const { return child_.pid(); }
  bool alive();
  /// Sends a signal (SIGTERM, SIGKILL, SIGSTOP, SIGCONT ...).
  void signal(int sig);
  /// Waits for exit up to `timeout`; returns the exit code, 128+signal, or -1 on timeout.
  int wait(std::chrono::milliseconds timeout);
  /// SIGTERM, wait up to `grace`, then SIGKILL. Returns the exit status as wait().
  int stop(std::chrono::milliseconds grace = std::chrono::seconds(5));
  const std::string& log_path() const { return log_; }
  /// The log's contents so far.
  std::string output() const;

 private:
  std::string name_;
  std::string log_;
  process::ChildProcess child_;
};

/// <build>/bin/<name>.
std::string bin(const std::string& name);
/// The working directory of the services this test case starts (one per case, created):
/// what they keep under run/ (journals, mission.json) is there.
std::string state_dir();
/// The source tree root (USAR_SOURCE_DIR).
std::string source_dir();
/// The build tree root (USAR_BUILD_DIR).
std::string build_dir();
/// This test's DDS domain (USAR_DOMAIN, set per test by CMake; 100 outside ctest).
int test_domain();

/// Ports for this test's HMI bridge, derived from its DDS domain so parallel
/// tests never collide: Foxglove WebSocket 20000 + 2 domain, HTTP one above.
int test_ws_port();
int test_http_port();
/// {"--set", "hmi.foxglove.port=...", "--set", "hmi.http.port=..."}.
std::vector<std::string> port_overrides();

/// Polls `pred` every 20 ms until it is true or `timeout` passes.
bool wait_until(const std::function<bool()>& pred, std::chrono::milliseconds timeout);

}  // namespace usar::testing
