#include "trials/core/trial_system.h"

namespace usar::trials {

bool has_operator(const TrialSpec& t) { return t.system != ControlSystem::kAutonomous; }

std::vector<ProcessSpec> trial_system(const TrialSpec& t, const std::vector<std::string>& robot_ids,
                                      const TrialFiles& files) {
  const std::vector<std::string> common{"--profile", files.layer_file};
  std::string robots;
  for (const auto& id : robot_ids) robots += (robots.empty() ? "" : ",") + id;
  auto with = [&](std::vector<std::string> extra) {
    auto args = common;
    args.insert(args.end(), extra.begin(), extra.end());
    return args;
  };
  std::vector<ProcessSpec> out;
  out.push_back({"intervention", "usar_intervention", common});
  out.push_back({"hmi", "usar_bridge", common});
  if (has_operator(t)) {
    std::vector<std::string> op{"--operator", files.operator_file, "--policy",
                                t.system == ControlSystem::kTeleoperated ? "teleoperated" : "blending", "--seed",
                                std::to_string(t.seed), "--stats", files.stats_file};
    if (!files.trial_end_file.empty()) op.insert(op.end(), {"--trial-end", files.trial_end_file});
    out.push_back({"operator", "usar_operator", with(op)});
  }
  out.push_back({"controller", "usar_controller", with({"--robots", robots})});
  out.push_back({"sim", "usar_sim", common});
  return out;
}

}  // namespace usar::trials
