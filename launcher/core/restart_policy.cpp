#include "launcher/core/restart_policy.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <utility>

namespace usar::launch {

ServiceRole role_of_program(const std::string& program) {
  if (program == "usar_sim") return ServiceRole::kSim;
  if (program == "usar_controller") return ServiceRole::kController;
  if (program == "usar_intervention") return ServiceRole::kIntervention;
  if (program == "usar_bridge") return ServiceRole::kBridge;
  return ServiceRole::kOther;
}

std::string ExitCause::text() const {
  return exited ? "code " + std::to_string(code) : "signal " + std::to_string(signal);
}

std::string ordinal(int n) {
  const int tens = n % 100;
  const char* suffix = "th";
  if (tens < 11 || tens > 13) {
    switch (n % 10) {
      case 1: suffix = "st"; break;
      case 2: suffix = "nd"; break;
      case 3: suffix = "rd"; break;
      default: break;
    }
  }
  return std::to_string(n) + suffix;
}

const char* role_name(ServiceRole r) {
  switch (r) {
    case ServiceRole::kSim: return "sim";
    case ServiceRole::kController: return "controller";
    case ServiceRole::kIntervention: return "intervention";
    case ServiceRole::kBridge: return "bridge";
    case ServiceRole::kOther: break;
  }
  return "service";
}

namespace {

std::string number(double v) {
  char buf[32];
  std::snprintf(buf, sizeof buf, "%g", v);
  return buf;
}

}  // namespace

std::string describe(const ServiceState& s) {
  const std::string who = role_name(s.role);
  const std::string last = s.last_exit.empty() ? "" : "last exit: " + s.last_exit;
  switch (s.state) {
    case ServiceStateKind::kRestarting:
      return who + " restarting (" + ordinal(s.restarts) + " time" + (last.empty() ? "" : ", " + last) + ")";
    case ServiceStateKind::kDown:
      return who + " down (restart budget spent" + (last.empty() ? "" : ", " + last) + ")";
    case ServiceStateKind::kStopped:
      return who + " stopped";
    case ServiceStateKind::kRunning:
      if (s.restarts == 0) return {};
      return who + " running (restarted " + std::to_string(s.restarts) + (s.restarts == 1 ? " time" : " times") +
             (last.empty() ? "" : ", " + last) + ")";
  }
  return {};
}

RestartPolicy::RestartPolicy(RestartConfig config) : config_(config) {}

double RestartPolicy::backoff_s(int n) const {
  const double b = config_.initial_backoff_s * std::pow(config_.backoff_factor, std::max(0, n - 1));
  return std::min(b, config_.max_backoff_s);
}

Decision RestartPolicy::on_death(const std::string& service, ServiceRole role, const ExitCause& cause, double now_s,
                                 const StalledPeer& stalled) {
  Decision d;
  const std::string how = service + " ended (" + cause.text() + ")";
  if (role == ServiceRole::kSim) {
    d.verdict = Verdict::kMissionOver;
    d.reason = how + ": the mission is over (a new sim would start the world afresh and teleport the robots)";
    return d;
  }
  if (!config_.enabled) {
    d.verdict = Verdict::kStopAll;
    d.reason = how + " and restarts are off (launch.restart.enabled: false)";
    return d;
  }
  History& h = history_[service];
  // A stalled DDS Security handshake is not a crash: it has its own budget for the whole run, per
  // peer, and past it the service runs on ignoring that peer's stalls rather than staying down,
  // because a peer that never answers its handshake may be an outsider, which must not take a
  // service down. Per peer, so that an outsider that spends its budget does not turn the watch off
  // for a later stall with a legitimate peer (docs/security.md, "A peer that never answers its
  // handshake"). The key is the GUID prefix the stalled handshake names: the subject a peer
  // announces before it is authenticated can be any (an outsider can announce one of ours).
  if (cause.exited && cause.code == kHandshakeRestartCode) {
    const int n = ++h.handshake[stalled.key];
    ++h.total;
    d.verdict = Verdict::kRestart;
    d.restart = h.total;
    d.delay_s = config_.initial_backoff_s;
    const bool past = n > config_.max_handshake_restarts;
    const std::string peer =
        stalled.key.empty() ? std::string("a peer it did not name")
                            : "'" + stalled.name + "' (" + stalled.key + ")";
    d.reason = how + ", a stalled DDS Security handshake: restarting it in " + number(d.delay_s) + " s (" +
               ordinal(n) + " handshake restart with " + peer + "; launch.restart.max_handshake_restarts: " +
               std::to_string(config_.max_handshake_restarts) + " per peer)";
    if (past && n == config_.max_handshake_restarts + 1) {
      // Said once: later restarts of this service carry the ignore list without a new line here.
      if (stalled.key.empty()) {
        d.reason += " with the stall watch off from now on (the peer was not reported: nothing to key the bound by)";
      } else {
        d.reason += " with that peer's stalls ignored from now on (a stall with any other peer still restarts it)";
      }
    }
    if (past) {
      if (stalled.key.empty())
        d.handshake_watch_off = true;
      else
        d.ignore_peer = stalled.key;
    }
    return d;
  }
  while (!h.restarts_at.empty() && now_s - h.restarts_at.front() >= config_.window_s) h.restarts_at.pop_front();
  const int spent = static_cast<int>(h.restarts_at.size());
  if (spent >= config_.max_restarts) {
    d.in_window = spent;
    d.verdict = role == ServiceRole::kBridge ? Verdict::kStopAll : Verdict::kGiveUp;
    d.reason = how + " past its restart budget (" + std::to_string(spent) + " restarts within " +
               number(config_.window_s) + " s; launch.restart.max_restarts: " +
               std::to_string(config_.max_restarts) + ")";
    d.reason += d.verdict == Verdict::kStopAll ? ": the run cannot go on without the bridge"
                                               : ": it stays down, the other services keep running";
    return d;
  }
  h.restarts_at.push_back(now_s);
  ++h.total;
  d.verdict = Verdict::kRestart;
  d.in_window = spent + 1;
  d.restart = h.total;
  d.delay_s = backoff_s(d.in_window);
  d.reason = how + ": restarting it in " + number(d.delay_s) + " s (" + ordinal(d.restart) + " restart; " +
             std::to_string(d.in_window) + " of " + std::to_string(config_.max_restarts) + " within " +
             number(config_.window_s) + " s)";
  return d;
}

}  // namespace usar::launch
