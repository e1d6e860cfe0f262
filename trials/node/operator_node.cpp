#include "trials/node/operator_node.h"

#include <string>
#include <thread>
#include <utility>

#include "common/core/log.h"
#include "system/node/node_main.h"
#include "trials/core/view_digest.h"

namespace usar::trials {

namespace {

bool lockstep_of(const Profile& profile) {
  return profile.sim.clock.mode == sim::ClockMode::kLockstep && profile.sim.clock.lockstep_operators > 0;
}

/// The console's lockstep rates (the robots' publishing), or none in real time.
std::optional<OperatorConsole::Lockstep> console_lockstep(const Profile& profile) {
  if (!lockstep_of(profile)) return std::nullopt;
  return OperatorConsole::Lockstep{profile.controller.publish.status_every_ticks,
                                   profile.controller.publish.candidates_every_ticks};
}

std::chrono::steady_clock::duration wall(double s) {
  return std::chrono::duration_cast<std::chrono::steady_clock::duration>(std::chrono::duration<double>(s));
}

}  // namespace

OperatorNode::OperatorNode(const Profile& profile, OperatorProfile op)
    : op_(std::move(op)),
      lockstep_(lockstep_of(profile)),
      tick_s_(profile.sim.clock.tick_s),
      participant_(profile.dds, profile.qos, profile.time_scale(), "usar_operator"),
      inputs_(participant_, console_lockstep(profile), op_.operator_id),
      commands_(participant_),
      ready_(lockstep_ ? std::make_unique<lockstep::node::ReadyWriter>(participant_, op_.operator_id) : nullptr),
      timer_(op_.decision_period_s),
      rounds_(static_cast<Tick>(profile.sim.clock.lockstep_operator_every_ticks), profile.sim.clock.lockstep_timeout_s,
              profile.sim.clock.lockstep_wedged_s) {
  if (lockstep_ && !profile.sim.clock.lockstep_digest_dir.empty()) {
    const std::string file = profile.sim.clock.lockstep_digest_dir + "/operator.digest";
    digest_.open(file, "operator");
    log::info("operator") << "lockstep digest of every decision to " << file;
  }
  const Tick every = static_cast<Tick>(profile.sim.clock.lockstep_operator_every_ticks);
  if (lockstep_ && lockstep_period_differs(every, tick_s_, op_.decision_period_s))
    log::warn("operator") << "lockstep: the sim waits for the operator every " << every << " ticks ("
                          << format_number(static_cast<double>(every) * tick_s_) << " s), not every "
                          << format_number(op_.decision_period_s) << " s (decision_period_s): deciding at the sim's ticks";
  log::info("operator") << "simulated operator '" << op_.operator_id << "' ("
                        << (op_.policy == Policy::kTeleoperated ? "teleoperated" : "blending") << ", seed " << op_.seed
                        << "), deciding every "
                        << (lockstep_ ? std::to_string(every) + " ticks, in lockstep with the sim"
                                      : format_number(op_.decision_period_s) + " s of sim time");
}

void OperatorNode::run(double duration_s) {
  const auto start = std::chrono::steady_clock::now();
  if (lockstep_) {
    run_lockstep(start, duration_s);
    log::info("operator") << "lockstep: " << rounds_.incomplete_views() << " incomplete view(s), "
                          << rounds_.unanswered() << " unanswered command(s)";
  } else {
    run_realtime(start, duration_s);
  }
}

OperatorStats OperatorNode::stats(std::optional<SimTime> trial_end) {
  auto lock = inputs_.lock();
  OperatorStats s;
  // The commands of looks up to the trial's end (the system runs on for a tick or two after it,
  // a different number in each run); every command the model decided is sent (CommandSender).
  s.commands = model_ && trial_end ? model_->commands_decided(trial_end) : commands_.sent();
  s.accepted = inputs_.console().accepted();
  s.rejected = inputs_.console().rejected();
  s.incomplete_views = rounds_.incomplete_views();
  s.unanswered = rounds_.unanswered();
  if (model_) s.activity = model_->activity(trial_end);
  return s;
}

bool OperatorNode::ensure_model() {
  OperatorConsole& console = inputs_.console();
  if (!model_ && console.have_world()) model_ = std::make_unique<SimulatedOperator>(op_, console.robot_ids());
  return model_ != nullptr;
}

void OperatorNode::run_realtime(std::chrono::steady_clock::time_point start, double duration_s) {
  while (node::keep_running(stopping_, start, duration_s)) {
    std::vector<bridge::OperatorCommand> commands;
    std::string watch;
    {
      auto lock = inputs_.lock();
      OperatorConsole& console = inputs_.console();
      if (ensure_model()) {
        if (timer_.due(console.now())) {
          commands = model_->decide(console.view(op_.grid_cell_m, model_->attended()));
          timer_.decided(console.now());
        }
        // The panel switches cameras: what it showed before is gone.
        if (console.watch(model_->attended())) watch = model_->attended();
      }
    }
    if (!watch.empty() && !inputs_.watch_camera(watch))
      log::warn("operator") << "could not switch the camera view to " << watch;
    for (const auto& c : commands) commands_.send(c);
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
}

void OperatorNode::run_lockstep(std::chrono::steady_clock::time_point start, double duration_s) {
  while (node::keep_running(stopping_, start, duration_s)) {
    auto lock = inputs_.lock();
    if (!ensure_model()) {
      inputs_.wait(lock);
      continue;
    }
    if (!decide_tick(lock)) break;
    lock.unlock();
    ready_->ready(rounds_.tick());
    rounds_.next();
  }
}

bool OperatorNode::decide_tick(std::unique_lock<std::mutex>& lock) {
  const bool complete = await_view(lock);
  if (node::shutdown_requested()) return false;
  if (!complete && rounds_.count_incomplete_view())  // also the end of a run: the sim stopped at its duration
    log::warn("operator") << "lockstep: deciding tick " << rounds_.tick() << " without "
                          << inputs_.console().view_missing(rounds_.tick(), model_->attended()) << " ("
                          << rounds_.incomplete_views()
                          << " incomplete view(s)): this run is not reproducible decision for decision";
  OperatorView v = inputs_.console().view(op_.grid_cell_m, model_->attended());
  v.now = tick_start(rounds_.tick(), tick_s_);
  digest_view(digest_, rounds_.tick(), v, model_->attended());
  const auto commands = model_->decide(v);
  digest_commands(digest_, rounds_.tick(), commands);
  digest_.flush();
  send_in_order(lock, commands);
  inputs_.console().clear_replies();
  return true;
}

bool OperatorNode::await_view(std::unique_lock<std::mutex>& lock) {
  const auto deadline = std::chrono::steady_clock::now() + wall(rounds_.view_wait_s());
  const OperatorConsole& console = inputs_.console();
  bool complete = console.view_complete(rounds_.tick(), model_->attended());
  while (!complete && !node::shutdown_requested() && std::chrono::steady_clock::now() < deadline) {
    inputs_.wait(lock);
    complete = console.view_complete(rounds_.tick(), model_->attended());
  }
  return complete;
}

// A forwarded command is answered after its controller applied it, so all of them apply
// before the next tick, in order.
void OperatorNode::send_in_order(std::unique_lock<std::mutex>& lock,
                                 const std::vector<bridge::OperatorCommand>& commands) {
  for (const auto& c : commands) {
    const std::string id = bridge::header(c).command_id;
    lock.unlock();
    commands_.send(c);
    lock.lock();
    const auto deadline = std::chrono::steady_clock::now() + wall(rounds_.reply_wait_s());
    OperatorConsole& console = inputs_.console();
    bool answered = console.take_reply(id);
    while (!answered && !node::shutdown_requested() && std::chrono::steady_clock::now() < deadline) {
      inputs_.wait(lock);
      answered = console.take_reply(id);
    }
    if (!answered && rounds_.count_unanswered())
      log::warn("operator") << "lockstep: command '" << id << "' unanswered after "
                            << format_number(rounds_.reply_wait_s()) << " s (" << rounds_.unanswered()
                            << " so far): this run is not reproducible decision for decision";
  }
}

}  // namespace usar::trials
