// usar_operator: the trials' simulated operator (thesis 5.4) as its own
// program. It sees only what the operator console shows, read from the same
// DDS topics the console gets through the HMI bridge: the world's public
// description (rt/usar/world), robot status (pose, queued waypoints), the
// bridge's fleet state, merged map and victim registry, the alerts, the
// camera blobs of the robot it attends, and its own command replies. It never
// reads ground truth (rt/usar/truth/*, rt/usar/sim_robot_state):
// tests/integration/operator_truth_test.cpp checks its subscriptions over DDS
// discovery. It acts only through the operator API (rt/usar/operator/*).
//
// In lockstep with the simulation (sim.clock.lockstep_operators > 0) it decides at exactly
// every lockstep_operator_every_ticks-th tick, once its view of that tick is complete
// (ViewCompleteness), sends its commands one at a time, each once the last was answered
// (the bridge answers forwarded commands when the controller has applied them), and then
// reports the tick ready on rt/usar/lockstep/ready; the sim starts the next tick only then.
// That makes an operator trial deterministic for its seed (docs/trials.md, "Reproducibility").
// In that mode it merges the robots' own map updates (rt/usar/map_updates, which the bridge
// merges into the console's map with the same MergedMap) instead of reading the bridge's
// merged map, because each robot's status says which update is its last by a tick; and it
// receives every robot's camera frames, using only the attended robot's, since a key filter
// switched during a tick would miss the next frames.
//
// The node (trials/node/operator_node.h) does the work; this file parses the arguments, loads
// the configuration and runs it.
//
//   usar_operator --operator trials/config/operator.yaml [--policy teleoperated|blending] [--seed N]
//                 [--stats FILE] [--profile P] [--set k=v]... [--domain N] [--duration S]
#include <cmath>
#include <fstream>
#include <optional>
#include <stdexcept>
#include <string>

#include "common/core/log.h"
#include "system/node/node_main.h"
#include "trials/config/trials_yaml.h"
#include "trials/node/operator_node.h"

namespace {

using namespace usar;
using namespace usar::trials;

constexpr const char* kUsage =
    "usage: usar_operator --operator FILE [--policy teleoperated|blending] [--seed N] [--profile P] [--set k=v]...\n"
    "                     [--domain N] [--duration S]\n"
    "The trials' simulated operator: watches what the console shows and acts through the operator API.";

/// The operator model of `file` with the command line's overrides (`policy` "" = the file's).
OperatorProfile operator_profile(const std::string& file, const std::string& policy,
                                 const std::optional<unsigned long>& seed) {
  OperatorProfile op = load_operator_profile(file);
  if (policy == "teleoperated") op.policy = Policy::kTeleoperated;
  else if (policy == "blending") op.policy = Policy::kBlending;
  else if (!policy.empty()) throw std::invalid_argument("--policy '" + policy + "' is not allowed (allowed: teleoperated, blending)");
  if (seed) op.seed = *seed;
  return op;
}

}  // namespace

int main(int argc, char** argv) {
  return node::run("operator", [&] {
    // Our own flags and the shared service flags.
    std::string operator_file, policy, stats_file, trial_end_file;
    std::optional<unsigned long> seed;
    node::Args args;
    cli::ArgParser parser(kUsage);
    parser.option("--operator", "FILE", "the operator model (trials/config/operator.yaml)", operator_file)
        .option("--policy", "teleoperated|blending", "overrides the file's policy", policy)
        .option("--seed", "N", "overrides the file's seed",
                [&](const std::string& v) { seed = static_cast<unsigned long>(cli::to_unsigned(v)); })
        .option("--stats", "FILE", "writes what it did (commands sent, replies) to FILE (YAML) at exit", stats_file)
        .option("--trial-end", "FILE", "at exit, the trial's end (sim s) from FILE if it is there: its figures end there",
                trial_end_file);
    node::add_service_flags(parser, args);
    if (!parser.parse(argc, argv)) return 0;
    if (operator_file.empty()) throw cli::UsageError("--operator FILE is required\n" + std::string(kUsage));
    const Profile profile = node::load(args);
    OperatorProfile op = operator_profile(operator_file, policy, seed);
    node::install_signal_handlers();

    OperatorNode operator_node(profile, std::move(op));
    operator_node.run(args.duration_s);
    std::optional<SimTime> trial_end;
    if (std::ifstream in{trial_end_file}; !trial_end_file.empty() && in) {
      double s = 0.0;
      if (in >> s && std::isfinite(s) && s >= 0.0) trial_end = SimTime::from_seconds(s);
    }
    const OperatorStats stats = operator_node.stats(trial_end);
    // The log line is for people; programs read the stats file (usar_trials: operator_commands).
    log::info("operator") << "done: " << stats.commands << " command(s) sent, " << stats.accepted << " accepted, "
                          << stats.rejected << " rejected";
    if (!stats_file.empty()) write_operator_stats(stats, stats_file);
    return 0;
  });
}
