#include "bench/support/service.h"

#include <algorithm>
#include <array>
#include <cstdio>
#include <stdexcept>
#include <string_view>

#include "bench/support/run.h"

namespace usar::bench {

// The programs whose main() calls node::install_signal_handlers() on every path that runs for
// longer than its start-up (a program added there belongs here).
constexpr std::array<std::string_view, 14> kUnblockingPrograms{
    "usar_sim",         "usar_controller", "usar_intervention",      "usar_bridge",     "usar_operator",
    "usar_launch",      "usar_soak",       "usar_record_dds",        "usar_replay_dds", "usar_record_perception",
    "usar_alert_score", "loop",            "security_hostile_peer",  "launcher_signal_probe"};

bool unblocks_stop_signals(const std::string& program) {
  const std::string name = std::filesystem::path(program).filename().string();
  return std::find(kUnblockingPrograms.begin(), kUnblockingPrograms.end(), name) != kUnblockingPrograms.end();
}

process::ChildOptions service_options(const Service& s, const std::filesystem::path& bin) {
  process::ChildOptions o;
  o.argv = {s.program.find('/') != std::string::npos || bin.empty() ? s.program : (bin / s.program).string()};
  o.argv.insert(o.argv.end(), s.args.begin(), s.args.end());
  o.env = s.env;
  o.block_stop_signals = unblocks_stop_signals(s.program);
  o.working_dir = s.run_dir.string();
  if (!s.log.empty()) {
    o.output = process::OutputMode::kFile;
    o.output_file = s.log;
  }
  o.stop_grace = s.stop_grace;
  return o;
}

process::ChildProcess start_service(const Service& s) { return process::ChildProcess(service_options(s, build_dir() / "bin")); }

std::vector<std::string> profile_args(const std::string& profile, int domain, const std::vector<std::string>& sets) {
  std::vector<std::string> out{"--profile", profile, "--set", "dds.domain=" + std::to_string(domain)};
  for (const auto& s : sets) out.insert(out.end(), {"--set", s});
  return out;
}

int ServiceFlags::resolved_domain(int fallback) const { return domain >= 0 ? domain : domain_from_env(fallback); }

void add_service_flags(cli::ArgParser& parser, ServiceFlags& flags, int default_domain, const std::string& set_help) {
  parser.option("--domain", "D", "DDS domain (default: USAR_DOMAIN, else " + std::to_string(default_domain) + ")", flags.domain)
      .repeated("--set", "key=value", set_help, flags.sets);
}

std::optional<int> parse_or_exit(const cli::ArgParser& parser, int argc, const char* const* argv,
                                 const std::function<void()>& check) {
  try {
    if (!parser.parse(argc, argv)) return 0;
    if (check) check();
  } catch (const std::invalid_argument& e) {  // cli::UsageError, and a number that does not parse
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  return std::nullopt;
}

}  // namespace usar::bench
