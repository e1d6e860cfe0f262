#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

namespace usar::trials {

/// The DDS Security identities of a secure trial's processes (docs/trials.md, "Secure trials"):
/// folders of the study's trials kit (system/security/usar-security trials-kit).
struct TrialIdentities {
  std::string sim = "sim";
  std::string controller;                     ///< the one whose grant names exactly the trial's robots
  std::string intervention = "intervention";
  std::string bridge = "bridge";
  std::string simulated_operator = "trials_operator";  ///< operator topics and lockstep/ready, no ground truth
  std::string runner = "trials";              ///< reads ground truth
  std::string recorder = "trials";            ///< usar_trials --record: every topic, ground truth too
};

/// One controller identity of a trials kit and the robots its grant names (exactly these).
struct ControllerGrant {
  std::string identity;
  std::vector<std::string> robots;
};

/// One controller identity per distinct robot list of a study's trials, in order of first
/// appearance: "trials_controller_<n>" for the first list of n robots, "trials_controller_<n>_<j>"
/// for the j-th other list of n robots (j = 2, 3, ...).
std::vector<ControllerGrant> controller_grants(const std::vector<std::vector<std::string>>& robot_lists);

/// The identities of a trial whose world has `robots`; throws std::runtime_error naming the
/// robots if no grant of `grants` is exactly that list.
TrialIdentities trial_identities(const std::vector<ControllerGrant>& grants, const std::vector<std::string>& robots);

/// The arguments of `usar-security` that make (idempotently) the trials kit of `grants` in `dir`.
std::vector<std::string> trials_kit_args(const std::string& dir, const std::vector<ControllerGrant>& grants);

/// Wall seconds a secure trial may take to leave tick 0: every handshake and endpoint pairing the
/// lockstep start needs, as the secure system tests' per-event deadline (30 s).
inline constexpr double kSecureStartTimeoutS = 30.0;

/// Why a secure trial fails when its system has not left tick 0 after `waited_s` wall seconds
/// (none before kSecureStartTimeoutS); `not_authenticated` lists the participants the runner
/// discovered but never authenticated.
std::optional<std::string> secure_start_failure(double waited_s, const std::vector<std::string>& not_authenticated);

/// Why a secure trial that left tick 0 fails when its system has made no tick for `idle_s` wall
/// seconds since tick `tick` (none before kSecureStartTimeoutS): a peer that never converged, which
/// the sim waits for as long as its writer is matched (e.g. the sim started without it after its
/// start bound, and then waits at the operator's first decision tick), so the trial would otherwise
/// run into its timeout without saying why.
std::optional<std::string> secure_stall_failure(double idle_s, std::uint64_t tick);

/// What a finished secure trial reports that tells whether every peer was there all along.
struct SecureTrialHealth {
  std::uint64_t lockstep_timeouts = 0;       ///< the sim's: a barrier or operator gate passed on its timeout
  std::uint64_t truth_ticks_incomplete = 0;  ///< ground-truth ticks without every robot's sample
  std::uint64_t incomplete_views = 0;        ///< the simulated operator decided on a view not whole
  std::uint64_t unanswered = 0;              ///< the simulated operator's commands without a reply
  /// Ticks the intervention service released without every input (its last line; none: it
  /// did not say, e.g. it was killed): its alerts, which the operator acts on, then differ.
  std::optional<std::uint64_t> intervention_incomplete_ticks = std::uint64_t{0};
};

/// The ticks the intervention service released incomplete, from its log's last line
/// ("stopped (lockstep: N tick(s) released incomplete, M input(s) late)"); none without it.
std::optional<std::uint64_t> intervention_incomplete_ticks(const std::string& log_text);

/// Why a finished secure trial fails (none when sound): under DDS Security any of `h`'s counts
/// above zero is the Fast DDS 2.9.1 symptom of a peer whose handshake or endpoints never
/// converged, and the robots then did not do what the plain run makes them do.
std::optional<std::string> secure_trial_failure(const SecureTrialHealth& h);

}  // namespace usar::trials
