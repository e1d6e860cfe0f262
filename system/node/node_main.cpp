#include "system/node/node_main.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <thread>

#include "common/config/yaml_reader.h"
#include "common/core/log.h"

namespace usar::node {
namespace {

std::atomic<bool> g_shutdown{false};

void on_signal(int) { g_shutdown.store(true); }

}  // namespace

void add_service_flags(cli::ArgParser& parser, Args& a) {
  parser.option("--profile", "NAME|PATH", "the profile: a name in config/ or a YAML file (default: default)", a.profile)
      .repeated("--set", "key=value", "a profile override", a.overrides)
      .option("--domain", "N", "the DDS domain (the same as --set dds.domain=N)",
              [&a](const std::string& v) { a.overrides.push_back("dds.domain=" + v); })
      .option("--robots", "a,b,c", "the robots this process hosts",
              [&a](const std::string& v) { a.robots = cli::split_list(v); })
      .option("--duration", "S", "stop after S wall seconds (0: until a signal)", [&a](const std::string& v) {
        double s = -1.0;
        try {
          s = cli::to_double(v);
        } catch (const std::invalid_argument&) {
        }
        if (s < 0) throw std::invalid_argument("'" + v + "' is not a number of seconds >= 0");
        a.duration_s = s;
      });
}

Args parse_args(int argc, char** argv, const std::string& usage) {
  Args a;
  cli::ArgParser parser(usage);
  add_service_flags(parser, a);
  parser.positionals("ARG", "", a.positional);  // a program that takes some says so in `usage`
  if (!parser.parse(argc, argv)) std::exit(0);
  return a;
}

Profile load(const Args& args) { return load_profile(args.profile, args.overrides); }

void install_signal_handlers() {
  struct sigaction sa {};
  sa.sa_handler = on_signal;
  sigemptyset(&sa.sa_mask);
  sigaction(SIGINT, &sa, nullptr);
  sigaction(SIGTERM, &sa, nullptr);
  std::signal(SIGPIPE, SIG_IGN);
}

bool shutdown_requested() { return g_shutdown.load(); }
void request_shutdown() { g_shutdown.store(true); }

namespace {
std::atomic<bool> g_restart{false};
}  // namespace

void request_restart(const char* component, const std::string& why) {
  log::error(component) << why << "; exiting (code " << kRestartExitCode
                        << ") to be restarted with a new participant";
  g_restart.store(true);
  g_shutdown.store(true);
}

bool restart_requested() { return g_restart.load(); }

bool wait_for_shutdown(double seconds) {
  const auto start = std::chrono::steady_clock::now();
  while (!g_shutdown.load()) {
    if (seconds > 0 && std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() >= seconds)
      return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return true;
}

bool keep_running(const std::atomic<bool>& stopping, std::chrono::steady_clock::time_point start, double max_wall_s) {
  if (stopping.load() || g_shutdown.load()) return false;
  return max_wall_s <= 0 ||
         std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count() < max_wall_s;
}

int run(const char* component, const std::function<int()>& body) {
  try {
    const int rc = body();
    return g_restart.load() ? kRestartExitCode : rc;
  } catch (const config::ConfigError& e) {
    log::error(component) << e.what();
    return 2;
  } catch (const std::invalid_argument& e) {
    log::error(component) << e.what();
    return 2;
  } catch (const std::exception& e) {
    log::error(component) << "fatal: " << e.what();
    return 1;
  }
}

}  // namespace usar::node
