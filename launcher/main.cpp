// usar_launch PROFILE: starts every service of a profile as its own process,
// prefixes their logs, prints the console's address and a live status line per
// robot, stops everything cleanly on Ctrl-C / SIGTERM / --duration, and exits
// non-zero naming the culprit if a service dies.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <memory>

#include "common/config/yaml_reader.h"
#include "common/core/log.h"
#include "system/node/node_main.h"
#include "system/profile/profile.h"
#include "launcher/compose.h"
#include "launcher/mission.h"
#include "launcher/monitor.h"
#include "launcher/process_plan.h"
#include "launcher/supervisor.h"

namespace {

std::string bin_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  return std::filesystem::path(buf).parent_path().string();
}

}  // namespace

int main(int argc, char** argv) {
  using namespace usar;
  return node::run("launch", [&] {
    bool quiet = false, compose = false, new_mission = false, resume = false;
    node::Args args;
    cli::ArgParser parser(
        "usage: usar_launch PROFILE [--duration S] [--domain N] [--set key=value]... [--quiet] [--compose]"
        " [--new-mission | --resume]",
        "Starts every service of PROFILE as its own process and stops them together.");
    node::add_service_flags(parser, args);
    parser.flag("--quiet", "no live status lines", quiet)
        .flag("--compose", "print the docker-compose file of PROFILE instead of running it", compose)
        .flag("--new-mission", "start a new mission: the journals of the last one are set aside", new_mission)
        .flag("--resume", "continue the last mission (an error if it ran on another world)", resume)
        .positionals("PROFILE", "a name in config/ (default, lockstep, ...) or a path to a YAML profile",
                     args.positional, 1, 1);
    if (!parser.parse(argc, argv)) return 0;
    args.profile = args.positional[0];
    const std::string profile_path = std::filesystem::absolute(resolve_profile_path(args.profile)).string();
    const Profile profile = load_profile(profile_path, args.overrides);  // validated once, before anything starts
    if (compose) {
      std::fputs(launch::compose_file(profile, profile.name).c_str(), stdout);
      return 0;
    }
    // Children load the same file with the same overrides (and the resolved domain).
    auto overrides = args.overrides;
    overrides.push_back("dds.domain=" + std::to_string(profile.dds.domain));
    node::install_signal_handlers();

    if (new_mission && resume) throw cli::UsageError("--new-mission and --resume exclude each other");
    for (const auto& line : launch::begin_mission(profile, new_mission ? journal::MissionStart::kNew
                                                          : resume  ? journal::MissionStart::kResume
                                                                    : journal::MissionStart::kAuto))
      std::printf("[launch] %s\n", line.c_str());
    std::printf("USAR Teleautonomy: %s\n", summary(profile).c_str());
    if (profile.launch.bridge && profile.hmi.http.enabled)
      std::printf("operator console: http://%s:%d/\n", profile.hmi.http.host.c_str(), profile.hmi.http.port);
    if (profile.launch.bridge && profile.hmi.foxglove.enabled)
      std::printf("Foxglove / Lichtblick: ws://%s:%d (foxglove.websocket.v1)\n", profile.hmi.foxglove.host.c_str(),
                  profile.hmi.foxglove.port);
    std::fflush(stdout);

    std::filesystem::create_directories(profile.launch.run_dir);
    launch::Supervisor sup(bin_dir(), profile.launch.stop_grace_s, isatty(STDOUT_FILENO) != 0);
    for (const auto& spec : launch::plan_processes(profile, profile_path, overrides)) sup.start(spec);

    std::unique_ptr<launch::StatusMonitor> monitor;
    if (!quiet && profile.launch.status_period_s > 0) monitor = std::make_unique<launch::StatusMonitor>(profile);

    const auto start = std::chrono::steady_clock::now();
    auto last_status = start;
    int rc = 0;
    std::atomic<bool> never{false};
    while (node::keep_running(never, start, args.duration_s)) {
      auto exits = sup.poll(std::chrono::milliseconds(100));
      if (exits.size() == 1 && exits[0].name == "sim" && exits[0].clean) {
        std::printf("[launch] the simulation finished its run (sim.clock.max_duration_s)\n");
        break;
      }
      if (!exits.empty()) {
        for (const auto& e : exits) std::fprintf(stderr, "[launch] %s %s unexpectedly\n", e.name.c_str(), e.how.c_str());
        std::fprintf(stderr, "[launch] stopping the other services because %s died\n", exits.front().name.c_str());
        rc = 3;
        break;
      }
      if (monitor && std::chrono::duration<double>(std::chrono::steady_clock::now() - last_status).count() >=
                         profile.launch.status_period_s) {
        last_status = std::chrono::steady_clock::now();
        for (const auto& line : monitor->lines()) std::printf("%-12s| %s\n", "status", line.c_str());
        std::fflush(stdout);
      }
    }
    monitor.reset();
    if (rc == 0) std::printf("[launch] stopping all services\n");
    const auto bad = sup.stop_all();
    for (const auto& e : bad) {
      std::fprintf(stderr, "[launch] %s %s\n", e.name.c_str(), e.how.c_str());
      if (rc == 0) rc = 4;
    }
    if (rc == 0) std::printf("[launch] all services stopped cleanly\n");
    return rc;
  });
}
