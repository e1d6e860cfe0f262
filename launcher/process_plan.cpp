#include "launcher/process_plan.h"

#include <algorithm>

namespace usar::launch {

std::vector<ProcessSpec> plan_processes(const Profile& p, const std::string& profile_path,
                                        const std::vector<std::string>& overrides) {
  std::vector<std::string> common{"--profile", profile_path};
  for (const auto& o : overrides) {
    common.push_back("--set");
    common.push_back(o);
  }
  std::vector<ProcessSpec> out;
  if (p.launch.sim) out.push_back({"sim", "usar_sim", common});
  if (p.launch.controllers) {
    const auto ids = p.robot_ids();
    const std::size_t per = static_cast<std::size_t>(std::max(1, p.controller.robots_per_process));
    for (std::size_t i = 0; i < ids.size(); i += per) {
      const std::size_t n = std::min(per, ids.size() - i);
      std::string list, name = n == 1 ? ids[i] : "ctl_" + std::to_string(i + 1) + "-" + std::to_string(i + n);
      for (std::size_t k = 0; k < n; ++k) list += (k ? "," : "") + ids[i + k];
      auto args = common;
      args.push_back("--robots");
      args.push_back(list);
      out.push_back({name, "usar_controller", args, {ids.begin() + i, ids.begin() + i + n}});
    }
  }
  if (p.launch.intervention) out.push_back({"intervention", "usar_intervention", common});
  if (p.launch.bridge) out.push_back({"hmi", "usar_bridge", common});
  return out;
}

}  // namespace usar::launch
