#pragma once

#include <chrono>
#include <functional>
#include <memory>
#include <string_view>
#include <string>
#include <vector>

#include "common/process/child_process.h"
#include "launcher/core/restart_policy.h"
#include "launcher/process_plan.h"

namespace usar::launch {

/// Starts processes, prefixes their output lines with their names, and stops
/// them all: SIGTERM, then SIGKILL after a grace period. Each child runs in its
/// own process group so a terminal's Ctrl-C reaches only the launcher, which
/// then stops the children in order.
class Supervisor {
 public:
  Supervisor(std::string bin_dir, double stop_grace_s, bool colour);
  ~Supervisor();

  /// Where the children's output lines go instead of stdout (the live table keeps them): called
  /// from the children's output threads with the child's name and the line. Set it before start().
  using LineSink = std::function<void(const std::string& name, std::string_view line)>;
  void set_line_sink(LineSink sink) { sink_ = std::move(sink); }

  /// Starts one process; throws std::runtime_error if it cannot.
  void start(const ProcessSpec& spec);

  /// Starts the process `name` again (it must have ended) with the arguments it was first started
  /// with and `extra_args` after them; throws std::runtime_error if there is no such process or it
  /// cannot be started.
  void restart(const std::string& name, const std::vector<std::string>& extra_args = {});

  /// Forwards output and reaps children for up to `timeout`. Returns the name
  /// of a child that exited on its own (and its exit description), if any.
  struct Exit {
    std::string name;
    std::string how;  ///< "exited with code 3", "killed by signal 11 (Segmentation fault)"
    bool clean = false;
    ExitCause cause;  ///< exit code or signal
  };
  std::vector<Exit> poll(std::chrono::milliseconds timeout);

  /// Stops every running child (reverse start order), waiting at most the grace period each;
  /// one still running then has its threads logged as its own lines (thread_dump()) before it is
  /// killed. Returns the children that did not exit cleanly.
  std::vector<Exit> stop_all();

  bool any_running() const;

 private:
  struct Child {
    ProcessSpec spec;
    std::string name;
    int colour = 0;
    std::unique_ptr<process::ChildProcess> process;
    bool running = true;
  };
  void print(const Child& c, std::string_view line) const;
  void spawn(Child& c, const std::vector<std::string>& extra_args);
  std::string bin_dir_;
  double grace_s_;
  bool colour_;
  LineSink sink_;
  std::vector<std::unique_ptr<Child>> children_;
};

}  // namespace usar::launch
