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

using namespace usar;

std::string bin_dir() {
  char buf[4096];
  const ssize_t n = readlink("/proc/self/exe", buf, sizeof buf - 1);
  if (n <= 0) return ".";
  buf[n] = '\0';
  return std::filesystem::path(buf).parent_path().string();
}

struct LaunchArgs {
  node::Args service;
  bool quiet = false, compose = false, verbose = false, new_mission = false, resume = false;
};

// False for --help (the usage was printed).
bool parse_args(int argc, char** argv, LaunchArgs& a) {
  cli::ArgParser parser(
      "usage: usar_launch PROFILE [--duration S] [--domain N] [--set key=value]... [--quiet] [--verbose] [--compose]"
      " [--new-mission | --resume]",
      "Starts every service of PROFILE as its own process and stops them together.");
  node::add_service_flags(parser, a.service);
  parser.flag("--quiet", "no live status lines", a.quiet)
      .flag("--verbose", "every service log line and a status block every launch.status_period_s, on a terminal too",
            a.verbose)
      .flag("--compose", "print the docker-compose file of PROFILE instead of running it", a.compose)
      .flag("--new-mission", "start a new mission: the journals of the last one are set aside", a.new_mission)
      .flag("--resume", "continue the last mission (an error if it ran on another world)", a.resume)
      .positionals("PROFILE", "a name in config/ (default, lockstep, ...) or a path to a YAML profile",
                   a.service.positional, 1, 1);
  if (!parser.parse(argc, argv)) return false;
  if (a.new_mission && a.resume) throw cli::UsageError("--new-mission and --resume exclude each other");
  a.service.profile = a.service.positional[0];
  return true;
}

// The mission (new, resumed or continued) and what the operator needs to know: the
// profile's summary and where the console and Foxglove are. Returns the title and the
// console's URL (empty without one).
std::pair<std::string, std::string> announce(const Profile& profile, const LaunchArgs& a) {
  for (const auto& line : launch::begin_mission(profile, a.new_mission ? journal::MissionStart::kNew
                                                         : a.resume    ? journal::MissionStart::kResume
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
  return {title, console_url};
}

// Starts the plan's processes and supervises them until --duration, a signal, or a
// failure past the restart budget; then stops them all. The exit code: 0, 3 (a
// service failed for good) or 4 (a service did not stop cleanly).
int supervise(const Profile& profile, const std::vector<launch::ProcessSpec>& plan, const LaunchArgs& a,
              const std::string& title, const std::string& console_url) {
  std::filesystem::create_directories(profile.launch.run_dir);
  Profile own = profile;  // the launcher joins DDS as itself (identity "launcher")
  if (own.dds.security.enabled()) own.dds.security.identity = "launcher";
  // One participant for the monitor and the service states: two participants of one identity in
  // one process left the bridge unable to decode the service states under DDS Security
  // ("Error decoding encoded payload", docs/security.md).
  usar::dds::Participant participant(own.dds, own.qos, own.time_scale(), "usar_launch");
  std::unique_ptr<launch::StatusMonitor> monitor;
  if (!a.quiet && profile.launch.status_period_s > 0) monitor = std::make_unique<launch::StatusMonitor>(participant);
  launch::LiveDisplay display(launch::display_mode(a.verbose, isatty(STDOUT_FILENO) != 0, std::getenv("TERM")), title,
                              console_url, monitor.get(), profile.launch.status_period_s);
  launch::Supervisor sup(bin_dir(), profile.launch.stop_grace_s, isatty(STDOUT_FILENO) != 0);
  sup.set_line_sink([&](const std::string& name, std::string_view line) { display.on_child_line(name, line); });
  for (const auto& spec : plan) sup.start(spec);

  launch::ServiceTopic services(participant);  // the console learns of restarts through the bridge
  launch::Supervision supervision(sup, plan, profile.launch.restart, [&](const launch::ServiceState& s) {
    if (monitor) monitor->set_service(s);
    services.publish(s);
  });

  const auto start = std::chrono::steady_clock::now();
  int rc = 0;
  std::atomic<bool> never{false};
  while (node::keep_running(never, start, a.service.duration_s)) {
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
  for (const auto& e : sup.stop_all()) {
    std::fprintf(stderr, "[launch] %s %s\n", e.name.c_str(), e.how.c_str());
    if (rc == 0) rc = 4;
  }
  if (rc == 0) std::printf("[launch] all services stopped cleanly\n");
  return rc;
}

}  // namespace

int main(int argc, char** argv) {
  return usar::node::run("launch", [&] {
    LaunchArgs a;
    if (!parse_args(argc, argv, a)) return 0;
    const std::string profile_path = std::filesystem::absolute(resolve_profile_path(a.service.profile)).string();
    const Profile profile = load_profile(profile_path, a.service.overrides);  // validated once, before anything starts
    if (a.compose) {
      std::fputs(launch::compose_file(profile, profile.name).c_str(), stdout);
      return 0;
    }
    // Children load the same file with the same overrides (and the resolved domain).
    auto overrides = a.service.overrides;
    overrides.push_back("dds.domain=" + std::to_string(profile.dds.domain));
    node::install_signal_handlers();
    const auto [title, console_url] = announce(profile, a);
    return supervise(profile, launch::plan_processes(profile, profile_path, overrides), a, title, console_url);
  });
}
