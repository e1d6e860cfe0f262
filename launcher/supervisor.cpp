#include "launcher/supervisor.h"

#include <cstdio>
#include <stdexcept>

#include "common/core/params.h"
#include "launcher/thread_dump.h"

namespace usar::launch {

namespace {

// How long gdb may take to print every thread's backtrace of a service that did not stop.
constexpr std::chrono::milliseconds kGdbLimit{4000};

}  // namespace

Supervisor::Supervisor(std::string bin_dir, double stop_grace_s, bool colour)
    : bin_dir_(std::move(bin_dir)), grace_s_(stop_grace_s), colour_(colour) {}

Supervisor::~Supervisor() { stop_all(); }

void Supervisor::print(const Child& c, std::string_view line) const {
  if (sink_) {
    sink_(c.name, line);
    return;
  }
  const int n = static_cast<int>(line.size());
  if (colour_)
    std::printf("\033[%dm%-12s\033[0m| %.*s\n", c.colour, c.name.c_str(), n, line.data());
  else
    std::printf("%-12s| %.*s\n", c.name.c_str(), n, line.data());
  std::fflush(stdout);
}

void Supervisor::spawn(Child& c, const std::vector<std::string>& extra_args) {
  process::ChildOptions o;
  o.argv.push_back(bin_dir_ + "/" + c.spec.program);
  o.argv.insert(o.argv.end(), c.spec.args.begin(), c.spec.args.end());
  o.argv.insert(o.argv.end(), extra_args.begin(), extra_args.end());
  o.output = process::OutputMode::kLines;
  o.block_stop_signals = true;  // every service unblocks them once its handlers are installed
  o.on_line = [this, child = &c](std::string_view line) { print(*child, line); };
  o.stop_grace = std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::duration<double>(grace_s_));
  c.process.reset();  // the ended process's output thread is joined before the new one starts
  c.process = std::make_unique<process::ChildProcess>(std::move(o));
  c.running = true;
}

void Supervisor::start(const ProcessSpec& spec) {
  auto c = std::make_unique<Child>();
  c->spec = spec;
  c->name = spec.name;
  c->colour = 31 + static_cast<int>(children_.size() % 6);
  spawn(*c, {});
  children_.push_back(std::move(c));
}

void Supervisor::restart(const std::string& name, const std::vector<std::string>& extra_args) {
  for (auto& c : children_) {
    if (c->name != name) continue;
    if (c->running) throw std::runtime_error("cannot restart " + name + ": it is still running");
    spawn(*c, extra_args);
    return;
  }
  throw std::runtime_error("cannot restart " + name + ": the launcher did not start it");
}

std::vector<Supervisor::Exit> Supervisor::poll(std::chrono::milliseconds timeout) {
  std::vector<process::ChildProcess*> running;
  for (auto& c : children_)
    if (c->running) running.push_back(c->process.get());
  process::wait_any(running, timeout);
  std::vector<Exit> exits;
  for (auto& c : children_) {
    if (!c->running || c->process->running()) continue;
    c->running = false;
    const process::ExitStatus& s = *c->process->exit_status();
    exits.push_back({c->name, s.describe(), s.clean(), ExitCause{s.exited, s.code, s.signal}});
  }
  return exits;
}

std::vector<Supervisor::Exit> Supervisor::stop_all() {
  std::vector<Exit> bad;
  for (auto it = children_.rbegin(); it != children_.rend(); ++it) {
    Child& c = **it;
    if (!c.running) continue;
    c.process->request_stop();
    process::StopResult r;
    if (const auto s = c.process->wait(
            std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::duration<double>(grace_s_)))) {
      r.status = *s;
    } else {
      // Before the kill, what its threads wait for: the only trace of a stop that hangs.
      print(c, "did not exit within " + format_number(grace_s_) + " s of its stop; its threads before the kill:");
      for (const auto& line : thread_dump(c.process->pid(), kGdbLimit)) print(c, "  " + line);
      r = c.process->wait_or_kill(std::chrono::steady_clock::now());
    }
    c.running = false;
    if (r.killed)
      bad.push_back({c.name, "did not stop within " + format_number(grace_s_) + " s and was killed", false, ExitCause{false, 0, 9}});
    else if (!r.status.clean())
      bad.push_back({c.name, r.status.describe(), false, ExitCause{r.status.exited, r.status.code, r.status.signal}});
  }
  return bad;
}

bool Supervisor::any_running() const {
  for (const auto& c : children_)
    if (c->running) return true;
  return false;
}

}  // namespace usar::launch
