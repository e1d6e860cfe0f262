#include "trials/core/trial_security.h"

#include <algorithm>
#include <map>
#include <stdexcept>

namespace usar::trials {

namespace {

std::string joined(const std::vector<std::string>& v, const char* sep) {
  std::string out;
  for (const auto& s : v) out += (out.empty() ? "" : sep) + s;
  return out;
}

constexpr const char* kFlakeDoc =
    "Fast DDS 2.9.1, docs/security.md \"Open: secure participants that never converge\"";

}  // namespace

std::vector<ControllerGrant> controller_grants(const std::vector<std::vector<std::string>>& robot_lists) {
  std::vector<ControllerGrant> out;
  std::map<std::size_t, int> of_size;
  for (const auto& robots : robot_lists) {
    if (robots.empty()) continue;
    const bool known = std::any_of(out.begin(), out.end(), [&](const ControllerGrant& g) { return g.robots == robots; });
    if (known) continue;
    const int j = ++of_size[robots.size()];
    std::string name = "trials_controller_" + std::to_string(robots.size());
    if (j > 1) name += "_" + std::to_string(j);
    out.push_back({name, robots});
  }
  return out;
}

TrialIdentities trial_identities(const std::vector<ControllerGrant>& grants, const std::vector<std::string>& robots) {
  for (const auto& g : grants)
    if (g.robots == robots) {
      TrialIdentities ids;
      ids.controller = g.identity;
      return ids;
    }
  throw std::runtime_error("no controller identity of the trials kit names exactly the robots " + joined(robots, ",") +
                           " (the kit was made for another study's worlds)");
}

std::vector<std::string> trials_kit_args(const std::string& dir, const std::vector<ControllerGrant>& grants) {
  std::vector<std::string> args{"trials-kit", "--dir", dir};
  for (const auto& g : grants) {
    args.push_back("--controller");
    args.push_back(g.identity + "=" + joined(g.robots, ","));
  }
  return args;
}

std::optional<std::string> secure_start_failure(double waited_s, const std::vector<std::string>& not_authenticated) {
  if (waited_s < kSecureStartTimeoutS) return std::nullopt;
  std::string why = "the secure system did not leave tick 0 within " +
                    std::to_string(static_cast<int>(kSecureStartTimeoutS)) +
                    " s of wall time: a DDS Security handshake or endpoint pairing that never completed (" + kFlakeDoc +
                    ")";
  why += not_authenticated.empty() ? "; the runner authenticated every participant it discovered"
                                   : "; the runner never authenticated " + joined(not_authenticated, ", ");
  return why;
}

std::optional<std::string> secure_stall_failure(double idle_s, std::uint64_t tick) {
  if (idle_s < kSecureStartTimeoutS) return std::nullopt;
  return "the secure system stopped at tick " + std::to_string(tick) + ": no tick for " +
         std::to_string(static_cast<int>(kSecureStartTimeoutS)) +
         " s of wall time, a peer whose DDS Security handshake or endpoint pairing never completed (" + kFlakeDoc +
         "); no rows written";
}

std::optional<std::uint64_t> intervention_incomplete_ticks(const std::string& log_text) {
  static const std::string kStart = "stopped (lockstep: ", kEnd = " tick(s) released incomplete";
  const std::size_t at = log_text.rfind(kStart);
  if (at == std::string::npos) return std::nullopt;
  const std::size_t from = at + kStart.size(), end = log_text.find(kEnd, from);
  if (end == std::string::npos || end == from) return std::nullopt;
  const std::string n = log_text.substr(from, end - from);
  if (n.find_first_not_of("0123456789") != std::string::npos) return std::nullopt;
  return std::stoull(n);
}

std::optional<std::string> secure_trial_failure(const SecureTrialHealth& h) {
  std::vector<std::string> seen;
  if (h.lockstep_timeouts > 0) seen.push_back(std::to_string(h.lockstep_timeouts) + " lockstep timeout(s)");
  if (h.truth_ticks_incomplete > 0)
    seen.push_back(std::to_string(h.truth_ticks_incomplete) + " ground-truth tick(s) without every robot");
  if (h.incomplete_views > 0) seen.push_back(std::to_string(h.incomplete_views) + " incomplete operator view(s)");
  if (h.unanswered > 0) seen.push_back(std::to_string(h.unanswered) + " unanswered operator command(s)");
  if (!h.intervention_incomplete_ticks)
    seen.push_back("no final count of incomplete ticks from the intervention service");
  else if (*h.intervention_incomplete_ticks > 0)
    seen.push_back(std::to_string(*h.intervention_incomplete_ticks) +
                   " tick(s) the intervention service released without every input");
  if (seen.empty()) return std::nullopt;
  return "under DDS Security " + joined(seen, ", ") +
         ": a peer whose handshake or endpoints never converged (" + kFlakeDoc +
         "), so the robots did not do what the plain run makes them do; no rows written";
}

}  // namespace usar::trials
