#include "trials/node/trial_processes.h"

#include <chrono>

#include "trials/core/study_run.h"

namespace usar::trials {

namespace fs = std::filesystem;

namespace {

process::ChildOptions options(const ProcessSpec& spec, const fs::path& bin, const fs::path& dir) {
  process::ChildOptions o;
  o.argv.push_back((bin / spec.program).string());
  o.argv.insert(o.argv.end(), spec.args.begin(), spec.args.end());
  o.working_dir = dir.string();
  o.output = process::OutputMode::kFile;
  o.output_file = (dir / (spec.name + ".log")).string();
  o.core_dumps = true;
  // Every program of a trial is a service (trial_system()): each unblocks them once its
  // handlers are installed, so a stop sent before that waits for them (an early stop ends cleanly).
  o.block_stop_signals = true;
  return o;
}

}  // namespace

TrialProcesses::TrialProcesses(const std::vector<ProcessSpec>& system, const fs::path& bin, const fs::path& dir)
    : dir_(dir) {
  for (const auto& spec : system)
    children_.push_back({spec.name, std::make_unique<process::ChildProcess>(options(spec, bin, dir))});
}

std::optional<std::string> TrialProcesses::exited() {
  std::optional<std::string> why;
  for (auto& c : children_)
    if (!c.process->running()) {
      const auto& status = c.process->exit_status();
      why = exited_failure(c.name, status ? status->describe() : std::string(), (dir_ / (c.name + ".log")).string());
    }
  return why;
}

std::vector<std::string> TrialProcesses::stop() {
  std::vector<std::string> unclean;
  if (children_.empty()) return unclean;
  auto note = [&](const Child& c, const process::StopResult& r) {
    if (r.killed || !r.status.clean())
      unclean.push_back(c.name + ": " + r.status.describe() + (r.killed ? " (killed)" : ""));
  };
  note(children_.back(), children_.back().process->stop(std::chrono::milliseconds(3000)));
  for (auto& c : children_) c.process->request_stop();
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(3);
  for (std::size_t i = 0; i + 1 < children_.size(); ++i)
    note(children_[i], children_[i].process->wait_or_kill(deadline));
  return unclean;
}

}  // namespace usar::trials
