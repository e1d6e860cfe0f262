#include "launcher/faults/core/fault_checks.h"

#include <algorithm>
#include <cmath>
#include <cstdio>

#include "common/core/progress.h"

namespace usar::faults {

SafeStop check_safe_stop(const std::vector<SimSample>& since_kill, const std::string& robot, double timeout_s,
                         double tick_s, bool lockstep) {
  SafeStop out;
  constexpr double kEps = 1e-6;
  std::optional<double> first_command;
  bool commands_back = false;
  for (const SimSample& s : since_kill) {
    if (s.robot != robot) continue;
    if (!first_command) first_command = s.last_command_s;
    if (!out.after_s) {
      if (s.safe_stopped && s.command_lapse) {
        out.after_s = s.stamp_s - s.last_command_s;
      } else if (lockstep && s.last_command_s > *first_command + kEps) {
        commands_back = true;  // a command from the restarted controller, and no stop before it
        break;
      } else {
        out.longest_lapse_s = std::max(out.longest_lapse_s, s.stamp_s - s.last_command_s);
      }
    } else if (!s.safe_stopped) {
      out.resumed = true;
      break;
    }
  }
  char buf[160];
  // A sample stamped `timeout_s` after the last command precedes the tick that would stop the
  // robot (decided at its start, published at its end: stamp - last command = timeout + tick);
  // a command for that tick still comes in time.
  if (!out.after_s && commands_back && out.longest_lapse_s < timeout_s + tick_s - kEps) {
    out.required = false;  // sim time never reached the tick that stops the robot
  } else if (!out.after_s) {
    out.problem = robot + " never safe-stopped";
  } else if (*out.after_s < timeout_s - kEps || *out.after_s > timeout_s + tick_s + kEps) {
    std::snprintf(buf, sizeof buf, "%s safe-stopped %.3f s of sim time after its last command (allowed: %.3f .. %.3f s)",
                  robot.c_str(), *out.after_s, timeout_s, timeout_s + tick_s);
    out.problem = buf;
  } else if (!out.resumed) {
    out.problem = robot + " safe-stopped but did not resume";
  }
  return out;
}

std::set<std::string> lapse_stopped(const std::vector<SimSample>& samples, const std::set<std::string>& except) {
  std::set<std::string> out;
  for (const SimSample& s : samples)
    if (s.safe_stopped && s.command_lapse && except.count(s.robot) == 0) out.insert(s.robot);
  return out;
}

void SequenceLedger::seen(std::uint64_t n, const std::string& identity, int stage) {
  auto [it, fresh] = entries_.emplace(n, Entry{identity, stage});
  if (fresh) return;
  Entry& e = it->second;
  if (e.identity != identity) {
    conflicts_.push_back(what_ + " " + std::to_string(n) + " reused: first " + e.identity + ", then " + identity);
  } else if (stage < e.stage) {
    conflicts_.push_back(what_ + " " + std::to_string(n) + " (" + identity + ") went back from stage " +
                         std::to_string(e.stage) + " to " + std::to_string(stage));
  } else {
    e.stage = stage;
  }
}

std::vector<std::string> SequenceLedger::gaps() const {
  std::vector<std::string> out;
  const std::uint64_t top = newest();
  std::uint64_t expected = 1;
  for (const auto& [n, e] : entries_) {
    for (; expected < n; ++expected)
      out.push_back(what_ + " " + std::to_string(expected) + " missing (of 1.." + std::to_string(top) + ")");
    expected = n + 1;
  }
  return out;
}

std::vector<std::string> SequenceLedger::problems() const {
  std::vector<std::string> out = gaps();
  out.insert(out.end(), conflicts_.begin(), conflicts_.end());
  return out;
}

void ReplyLedger::sent(const std::string& command_id) { sent_.insert(command_id); }

void ReplyLedger::replied(const std::string& command_id, bool accepted) { replies_[command_id].push_back(accepted); }

std::size_t ReplyLedger::accepted_count() const {
  std::size_t n = 0;
  for (const auto& [id, r] : replies_)
    if (sent_.count(id) != 0 && std::find(r.begin(), r.end(), true) != r.end()) ++n;
  return n;
}

std::vector<std::string> ReplyLedger::problems() const {
  std::vector<std::string> out;
  for (const std::string& id : sent_) {
    auto it = replies_.find(id);
    if (it == replies_.end()) out.push_back("command " + id + ": no reply (lost)");
    else if (it->second.size() > 1)
      out.push_back("command " + id + ": " + std::to_string(it->second.size()) + " replies (one expected)");
  }
  for (const auto& [id, r] : replies_)
    if (sent_.count(id) == 0) out.push_back("reply to command " + id + ", which was never sent");
  return out;
}

std::vector<std::string> view_differences(const std::string& what, const std::map<std::string, std::string>& console,
                                          const std::map<std::string, std::string>& bridge, bool common_only) {
  std::vector<std::string> out;
  std::size_t common = 0;
  for (const auto& [k, v] : bridge) {
    auto it = console.find(k);
    if (it == console.end()) {
      if (!common_only) out.push_back(what + " " + k + " only in the bridge's view (DDS)");
      continue;
    }
    ++common;
    if (it->second != v) out.push_back(what + " " + k + " differs between the console (WebSocket) and the bridge (DDS)");
  }
  if (!common_only)
    for (const auto& [k, v] : console)
      if (bridge.count(k) == 0) out.push_back(what + " " + k + " only in the console's view (WebSocket)");
  if (common_only && common == 0) out.push_back(what + ": no sample in both views to compare");
  return out;
}

KillPlan::KillPlan(std::uint64_t seed, std::vector<std::string> services, double min_wait_s, double max_wait_s)
    : rng_(seed), services_(std::move(services)), min_wait_s_(min_wait_s), max_wait_s_(std::max(min_wait_s, max_wait_s)) {}

std::pair<std::string, double> KillPlan::next() {
  std::uniform_int_distribution<std::size_t> which(0, services_.size() - 1);
  std::uniform_real_distribution<double> wait(min_wait_s_, max_wait_s_);
  const std::string s = services_[which(rng_)];
  return {s, wait(rng_)};
}

std::string progress_line(int done, int total, double elapsed_s, double budget_s) {
  using progress::clock_text;
  std::string out = "kill " + std::to_string(done);
  if (total > 0)
    return out + "/" + std::to_string(total) + ", " + clock_text(elapsed_s) + " elapsed, " +
           progress::eta_text(progress::seconds_left(done, total, elapsed_s));
  return out + ", " + clock_text(elapsed_s) + " elapsed of " + clock_text(budget_s) + ", " +
         progress::eta_text(budget_s - elapsed_s);
}

}  // namespace usar::faults
