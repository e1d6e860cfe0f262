#pragma once

#include <sys/types.h>

#include <chrono>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace usar::process {

/// How a child ended.
struct ExitStatus {
  bool exited = false;  ///< true: it called exit() (`code`); false: a signal ended it (`signal`)
  int code = 0;
  int signal = 0;

  /// Exited with code 0.
  bool clean() const { return exited && code == 0; }
  /// The shell's convention: the exit code, or 128 + the signal.
  int shell_code() const { return exited ? code : 128 + signal; }
  /// "exited with code 3", "killed by signal 11 (Segmentation fault)".
  std::string describe() const;
};

/// What a stop (SIGTERM, then SIGKILL after a grace) came to.
struct StopResult {
  ExitStatus status;
  bool killed = false;  ///< it outlived the grace and was killed (SIGKILL to its process group)
};

/// Where a child's stdout and stderr go.
enum class OutputMode {
  kInherit,  ///< this process's stdout and stderr
  kFile,     ///< both into `output_file` (created or truncated)
  kLines,    ///< a pipe read by this process: `on_line` gets each line (without '\n')
};

struct ChildOptions {
  /// argv[0] is the program: a path (run as is) or a bare name (searched in PATH).
  std::vector<std::string> argv;
  /// "KEY=VALUE" entries set in the child on top of this process's environment.
  std::vector<std::string> env;
  /// The child's working directory (empty: this process's).
  std::string working_dir;
  OutputMode output = OutputMode::kInherit;
  std::string output_file;  ///< for OutputMode::kFile
  /// For OutputMode::kLines: called from the thread that reads the output
  /// (read_output(), wait(), wait_any(), stop()), once per line; a last line
  /// without '\n' is delivered when the child has exited.
  std::function<void(std::string_view line)> on_line;
  /// Lifts the core-dump size limit in the child (RLIMIT_CORE), so a crash
  /// leaves a core file in its working directory where the system allows it.
  bool core_dumps = false;
  /// How long the destructor waits after SIGTERM before SIGKILL.
  std::chrono::milliseconds stop_grace{5000};
  /// The child starts (execs) with SIGTERM and SIGINT blocked, so a stop sent before it has
  /// installed its handlers stays pending instead of killing it; only for programs that unblock
  /// them once their handlers are in place (every service: node::install_signal_handlers()).
  bool block_stop_signals = false;
};

/// A child process (plain POSIX, no middleware). It runs in its own process
/// group, so a terminal's Ctrl-C reaches only its parent, which stops it; it
/// is asked to stop (SIGTERM) if the thread that started it ends. RAII: a
/// destroyed ChildProcess that still runs is stopped (SIGTERM, then SIGKILL
/// to its group after `stop_grace`) and reaped, and whatever is left in its
/// process group once it has exited is killed, so it never leaves an orphan.
/// Not thread-safe: one thread owns it.
class ChildProcess {
 public:
  /// Starts the child. Throws std::runtime_error naming the program (and the
  /// file or folder) if it cannot be started: fork, the output file, the
  /// working directory or exec failing.
  explicit ChildProcess(ChildOptions options);
  ~ChildProcess();
  ChildProcess(const ChildProcess&) = delete;
  ChildProcess& operator=(const ChildProcess&) = delete;

  pid_t pid() const { return pid_; }
  /// The name used in messages: the basename of argv[0].
  const std::string& name() const { return name_; }

  /// Still running? Reads pending output; reaps the child if it has exited.
  bool running();
  /// How it ended, once reaped (running() returned false, wait() or stop() did).
  const std::optional<ExitStatus>& exit_status() const { return status_; }

  /// Sends `sig` to the child (not its group); nothing once it is reaped.
  void signal(int sig);
  /// Waits up to `timeout` for it to exit, reading its output meanwhile.
  /// Its status, or nothing if it still runs.
  std::optional<ExitStatus> wait(std::chrono::milliseconds timeout);
  /// As wait(), until `deadline`.
  std::optional<ExitStatus> wait_until(std::chrono::steady_clock::time_point deadline);

  /// Asks it to stop (SIGCONT, so a stopped child can act, then SIGTERM), without waiting.
  void request_stop();
  /// Waits until `deadline`, then kills its process group (SIGKILL); reaps it.
  StopResult wait_or_kill(std::chrono::steady_clock::time_point deadline);
  /// request_stop(), then wait_or_kill(now + grace).
  StopResult stop(std::chrono::milliseconds grace);

  /// Reads whatever output is pending without blocking (OutputMode::kLines).
  void read_output();

 private:
  friend void wait_any(const std::vector<ChildProcess*>& children, std::chrono::milliseconds timeout);

  bool try_reap();
  void reap_blocking();
  void finish(int wait_status);
  void drain(bool at_exit);
  void close_fds();

  ChildOptions options_;
  std::string name_;
  pid_t pid_ = -1;
  int pidfd_ = -1;  ///< readable once the child has exited (-1 where the kernel has no pidfd)
  int out_fd_ = -1;
  std::string partial_;
  std::optional<ExitStatus> status_;
};

/// Waits until one of `children` writes output or exits, or `timeout`
/// passes, then reads every child's pending output (line callbacks run here).
/// It does not reap: call running() on each afterwards.
void wait_any(const std::vector<ChildProcess*>& children, std::chrono::milliseconds timeout);

}  // namespace usar::process
