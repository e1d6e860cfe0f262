#pragma once

#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "common/process/child_process.h"
#include "trials/core/trial_system.h"

namespace usar::trials {

/// The running processes of one trial, each in its own process group with its
/// output in <dir>/<name>.log (and a core dump beside it, where the system's
/// core_pattern allows, kept for failed trials). Never leaves one running.
class TrialProcesses {
 public:
  /// Starts `system` in order, the programs from `bin`, each in working dir `dir`.
  TrialProcesses(const std::vector<ProcessSpec>& system, const std::filesystem::path& bin,
                 const std::filesystem::path& dir);

  /// Why the trial fails if a process has exited (the first found, reaped), else none.
  std::optional<std::string> exited();
  /// Stops the sim first (no more ticks, SIGKILL after 3 s), then the rest at once
  /// (each takes a while to leave DDS): SIGTERM, SIGKILL after 3 s. Each starts with SIGTERM and
  /// SIGINT blocked until its handlers are installed, so even a stop at once after the start
  /// ends it cleanly. Those that did not exit with code 0 by themselves: "name: how".
  std::vector<std::string> stop();

 private:
  struct Child {
    std::string name;
    std::unique_ptr<process::ChildProcess> process;
  };
  std::filesystem::path dir_;
  std::vector<Child> children_;
};

}  // namespace usar::trials
