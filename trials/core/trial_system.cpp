#include "trials/core/trial_system.h"

namespace usar::trials {

bool has_operator(const TrialSpec& t) { return t.system != ControlSystem::kAutonomous; }

std::vector<ProcessSpec> trial_system(const TrialSpec& t, const std::vector<std::string>& robot_ids,
                                      const TrialFiles& files) {
  const std::vector<std::string> profile{"--profile", files.layer_file};
  // Under DDS Security every process joins as its own identity (docs/trials.md, "Secure trials").
  auto as = [&](const std::string TrialIdentities::*who) {
    auto args = profile;
    if (files.identities) args.insert(args.end(), {"--set", "dds.security.identity=" + (*files.identities).*who});
    return args;
  };
  std::string robots;
  for (const auto& id : robot_ids) robots += (robots.empty() ? "" : ",") + id;
  auto with = [&](const std::string TrialIdentities::*who, std::vector<std::string> extra) {
    auto args = as(who);
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  std::vector<ProcessSpec> out;
  out.push_back({"intervention", "usar_intervention", as(&TrialIdentities::intervention)});
  out.push_back({"hmi", "usar_bridge", as(&TrialIdentities::bridge)});
  if (has_operator(t)) {
    std::vector<std::string> op{"--operator", files.operator_file, "--policy",
                                t.system == ControlSystem::kTeleoperated ? "teleoperated" : "blending", "--seed",
                                std::to_string(t.seed), "--stats", files.stats_file};
    if (!files.trial_end_file.empty()) op.insert(op.end(), {"--trial-end", files.trial_end_file});
    out.push_back({"operator", "usar_operator", with(&TrialIdentities::simulated_operator, op)});
  }
  out.push_back({"controller", "usar_controller", with(&TrialIdentities::controller, {"--robots", robots})});
  out.push_back({"sim", "usar_sim", as(&TrialIdentities::sim)});
  return out;
}

}  // namespace usar::trials
