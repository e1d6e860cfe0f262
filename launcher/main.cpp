// usar_launch PROFILE: starts every service of a profile as its own process,
// prefixes their logs, shows the console's address and a live table of the robots
// (launcher/live_display.h), stops everything cleanly on Ctrl-C / SIGTERM / --duration, restarts a
// service that dies (launch.restart), and exits non-zero naming the culprit if
// the sim dies or the bridge dies past its restart budget.
#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <memory>

#include "common/config/yaml_reader.h"
#include "common/core/log.h"
#include "system/node/node_main.h"
#include "system/profile/profile.h"
#include "launcher/compose.h"
#include "launcher/live_display.h"
#include "launcher/mission.h"
#include "launcher/monitor.h"
#include "launcher/process_plan.h"
#include "launcher/service_topic.h"
#include "launcher/supervision.h"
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
    bool quiet = false, compose = false, verbose = false, new_mission = false, resume = false;
    node::Args args;
    cli::ArgParser parser(
        "usage: usar_launch PROFILE [--duration S] [--domain N] [--set key=value]... [--quiet] [--verbose] [--compose]"
        " [--new-mission | --resume]",
        "Starts every service of PROFILE as its own process and stops them together.");
    node::add_service_flags(parser, args);
    parser.flag("--quiet", "no live status lines", quiet)
        .flag("--verbose", "every service log line and a status block every launch.status_period_s, on a terminal too", verbose)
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
    const std::string title = "USAR Teleautonomy: " + summary(profile);
    std::string console_url;
    if (profile.launch.bridge && profile.hmi.http.enabled)
      console_url = "http://" + profile.hmi.http.host + ":" + std::to_string(profile.hmi.http.port) + "/";
    std::printf("%s\n", title.c_str());
    if (!console_url.empty()) std::printf("operator console: %s\n", console_url.c_str());
    if (profile.launch.bridge && profile.hmi.foxglove.enabled)
      std::printf("Foxglove / Lichtblick: ws://%s:%d (foxglove.websocket.v1)\n", profile.hmi.foxglove.host.c_str(),
                  profile.hmi.foxglove.port);
    std::fflush(stdout);

    std::filesystem::create_directories(profile.launch.run_dir);
    std::unique_ptr<launch::StatusMonitor> monitor;
    Profile own = profile;  // the launcher joins DDS as itself (identity "launcher")
    if (own.dds.security.enabled()) own.dds.security.identity = "launcher";
    if (!quiet && profile.launch.status_period_s > 0) monitor = std::make_unique<launch::StatusMonitor>(own);
    launch::LiveDisplay display(launch::display_mode(verbose, isatty(STDOUT_FILENO) != 0, std::getenv("TERM")), title,
                                console_url, monitor.get(), profile.launch.status_period_s);
    launch::Supervisor sup(bin_dir(), profile.launch.stop_grace_s, isatty(STDOUT_FILENO) != 0);
    const auto plan = launch::plan_processes(profile, profile_path, overrides);
    sup.set_line_sink([&](const std::string& name, std::string_view line) { display.on_child_line(name, line); });
    for (const auto& spec : plan) sup.start(spec);

    launch::ServiceTopic services(own);  // the console learns of restarts through the bridge
    launch::Supervision supervision(sup, plan, profile.launch.restart, [&](const launch::ServiceState& s) {
      if (monitor) monitor->set_service(s);
      services.publish(s);
    });

    const auto start = std::chrono::steady_clock::now();
    int rc = 0;
    std::atomic<bool> never{false};
    while (node::keep_running(never, start, args.duration_s)) {
      const auto exits = sup.poll(std::chrono::milliseconds(100));
      const double now_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      const auto outcome = supervision.step(exits, now_s);
      if (outcome == launch::Supervision::Outcome::kFinished) break;
      if (outcome == launch::Supervision::Outcome::kFailed) {
        rc = 3;
        break;
      }
      display.tick(now_s);
    }
    display.finish();  // the last frame; the children's lines while they stop go straight to stdout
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
