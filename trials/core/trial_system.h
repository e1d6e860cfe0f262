#pragma once

#include <optional>
#include <string>
#include <vector>

#include "trials/core/study.h"
#include "trials/core/trial_security.h"

namespace usar::trials {

/// One process of a trial's system.
struct ProcessSpec {
  std::string name;               ///< its log is <trial logs>/<name>.log
  std::string program;            ///< the executable's name, beside the runner's
  std::vector<std::string> args;
};

/// What every process of a trial is started with.
struct TrialFiles {
  std::string layer_file;     ///< the trial's profile layer (trial.yaml), absolute
  std::string operator_file;  ///< the simulated operator's profile, absolute
  std::string stats_file;     ///< where the operator writes its stats at exit, absolute
  /// Where the runner writes the trial's end (sim s) before it stops the system; the operator's
  /// figures end there (empty: none, they end at its last look).
  std::string trial_end_file = {};
  /// Under DDS Security each process's identity (`--set dds.security.identity=NAME`); none: plain.
  std::optional<TrialIdentities> identities = std::nullopt;
};

/// The processes of trial `t` in the order they must start (the sim, last,
/// waits in lockstep for the controllers): usar_intervention, usar_bridge,
/// usar_operator (teleoperated and blending trials only), one usar_controller
/// hosting `robot_ids`, usar_sim; with `files.identities`, each with its identity.
std::vector<ProcessSpec> trial_system(const TrialSpec& t, const std::vector<std::string>& robot_ids,
                                      const TrialFiles& files);

/// Whether trial `t` runs the simulated operator (and so reports its command count).
bool has_operator(const TrialSpec& t);

}  // namespace usar::trials
