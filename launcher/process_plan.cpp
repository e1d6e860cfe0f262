#include "launcher/process_plan.h"

#include <algorithm>

#include "common/core/params.h"

namespace usar::launch {

std::vector<ProcessSpec> plan_processes(const Profile& p, const std::string& profile_path,
                                        const std::vector<std::string>& overrides, HandshakeReports reports) {
  std::vector<std::string> common{"--profile", profile_path};
  for (const auto& o : overrides) {
    common.push_back("--set");
    common.push_back(o);
  }
  // With DDS Security each process joins with its own identity (docs/security.md), and a service
  // whose handshake stalls exits to be restarted (launch.restart.handshake_timeout_s); without,
  // the arguments stay as they were.
  const bool restart_stalls = p.launch.restart.enabled && p.launch.restart.handshake_timeout_s > 0.0;
  auto as = [&](std::vector<std::string> args, const std::string& identity) {
    if (p.dds.security.enabled()) {
      args.push_back("--set");
      args.push_back("dds.security.identity=" + identity);
      if (restart_stalls) {
        args.push_back("--set");
        args.push_back("dds.security.handshake_timeout_s=" + format_number(p.launch.restart.handshake_timeout_s));
      }
    }
    return args;
  };
  // The launcher bounds the stall restarts per service and peer: each service but the sim (which
  // only logs a stall) says which peer stalled in a file of its own.
  auto report = [&](ProcessSpec s) {
    if (p.dds.security.enabled() && restart_stalls && reports == HandshakeReports::kWritten) {
      s.handshake_report = p.launch.run_dir + "/" + s.name + ".handshake_stall";
      s.args.push_back("--set");
      s.args.push_back("dds.security.handshake_report=" + s.handshake_report);
    }
    return s;
  };
  std::vector<ProcessSpec> out;
  if (p.launch.sim) out.push_back({"sim", "usar_sim", as(common, "sim")});
  if (p.launch.controllers) {
    const auto ids = p.robot_ids();
    const std::size_t per = static_cast<std::size_t>(std::max(1, p.controller.robots_per_process));
    for (std::size_t i = 0; i < ids.size(); i += per) {
      const std::size_t n = std::min(per, ids.size() - i);
      std::string list, name = n == 1 ? ids[i] : "ctl_" + std::to_string(i + 1) + "-" + std::to_string(i + n);
      for (std::size_t k = 0; k < n; ++k) list += (k ? "," : "") + ids[i + k];
      auto args = as(common, "controller_" + std::to_string(i / per + 1));
      args.push_back("--robots");
      args.push_back(list);
      out.push_back(report({name, "usar_controller", args, {ids.begin() + i, ids.begin() + i + n}}));
    }
  }
  if (p.launch.intervention) out.push_back(report({"intervention", "usar_intervention", as(common, "intervention")}));
  if (p.launch.bridge) out.push_back(report({"hmi", "usar_bridge", as(common, "bridge")}));
  return out;
}

}  // namespace usar::launch
