#include "launcher/supervision.h"

#include "common/dds/peer_authentication.h"
#include "system/node/node_main.h"

#include <algorithm>
#include <cstdio>
#include <stdexcept>
#include <utility>

namespace usar::launch {

static_assert(kHandshakeRestartCode == node::kRestartExitCode,
              "the launcher must know the exit code of a service restarting for a stalled handshake");

Supervision::Supervision(Supervisor& supervisor, const std::vector<ProcessSpec>& plan, RestartConfig config,
                         std::function<void(const ServiceState&)> on_change)
    : supervisor_(supervisor), policy_(config), on_change_(std::move(on_change)) {
  for (const auto& p : plan) {
    ServiceState s;
    s.service = p.name;
    s.role = role_of_program(p.program);
    s.robots = p.robots;
    states_.push_back(std::move(s));
    if (!p.handshake_report.empty()) {
      reports_[p.name] = p.handshake_report;
      dds::take_handshake_report(p.handshake_report);  // one left by an earlier run names no peer of this one
    }
  }
  for (const auto& s : states_) changed(s);
}

ServiceState& Supervision::state(const std::string& name) {
  for (auto& s : states_)
    if (s.service == name) return s;
  throw std::runtime_error("the launcher has no service named " + name);
}

void Supervision::changed(const ServiceState& s) {
  if (on_change_) on_change_(s);
}

Supervision::Outcome Supervision::step(const std::vector<Supervisor::Exit>& exits, double now_s) {
  for (const auto& e : exits)
    if (e.name == "sim" && e.clean) {
      std::printf("[launch] the simulation finished its run (sim.clock.max_duration_s)\n");
      std::fflush(stdout);
      return Outcome::kFinished;
    }
  Outcome outcome = Outcome::kContinue;
  for (const auto& e : exits) {
    ServiceState& s = state(e.name);
    s.last_exit = e.cause.text();
    std::fprintf(stderr, "[launch] %s %s unexpectedly\n", e.name.c_str(), e.how.c_str());
    StalledPeer stalled;
    if (e.cause.exited && e.cause.code == kHandshakeRestartCode && reports_.count(e.name)) {
      auto [key, name] = dds::take_handshake_report(reports_[e.name]);
      stalled = {std::move(key), std::move(name)};
    }
    const Decision d = policy_.on_death(e.name, s.role, e.cause, now_s, stalled);
    std::fprintf(stderr, "[launch] %s\n", d.reason.c_str());
    if (d.handshake_watch_off) watch_off_.insert(e.name);
    if (!d.ignore_peer.empty()) {
      auto& ignored = ignored_[e.name];
      if (std::find(ignored.begin(), ignored.end(), d.ignore_peer) == ignored.end()) ignored.push_back(d.ignore_peer);
    }
    switch (d.verdict) {
      case Verdict::kRestart:
        s.state = ServiceStateKind::kRestarting;
        s.restarts = d.restart;
        due_[e.name] = now_s + d.delay_s;
        break;
      case Verdict::kGiveUp:
        s.state = ServiceStateKind::kDown;
        due_.erase(e.name);
        break;
      case Verdict::kStopAll:
      case Verdict::kMissionOver:
        s.state = ServiceStateKind::kDown;
        if (outcome == Outcome::kContinue)
          std::fprintf(stderr, "[launch] stopping the other services because %s died\n", e.name.c_str());
        outcome = Outcome::kFailed;
        break;
    }
    std::printf("[launch] %s: %s\n", e.name.c_str(), describe(s).c_str());
    std::fflush(stdout);
    std::fflush(stderr);
    changed(s);
  }
  if (outcome != Outcome::kContinue) return outcome;
  for (auto it = due_.begin(); it != due_.end();) {
    if (it->second > now_s) {
      ++it;
      continue;
    }
    ServiceState& s = state(it->first);
    // A restarted controller takes back what the operator had set on its robots (its state files).
    std::vector<std::string> extra;
    if (s.role == ServiceRole::kController) extra = {"--set", "controller.restore_state=true"};
    // Later arguments win: past the bound of stalls it did not name a peer for, a service runs without the watch.
    if (watch_off_.count(s.service)) extra.insert(extra.end(), {"--set", "dds.security.handshake_timeout_s=0"});
    // Past its bound with a peer, a service ignores that peer's stalls (and still restarts on any other's).
    if (const auto ig = ignored_.find(s.service); ig != ignored_.end()) {
      std::string list;
      for (const auto& peer : ig->second) list += (list.empty() ? "" : ", ") + peer;
      extra.insert(extra.end(), {"--set", "dds.security.handshake_ignore=[" + list + "]"});
    }
    supervisor_.restart(s.service, extra);
    s.state = ServiceStateKind::kRunning;
    std::printf("[launch] %s: %s\n", s.service.c_str(), describe(s).c_str());
    std::fflush(stdout);
    changed(s);
    it = due_.erase(it);
  }
  return Outcome::kContinue;
}

}  // namespace usar::launch
