#include "system/node/node_main.h"

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/config/yaml_reader.h"
#include "common/core/log.h"

namespace usar::node {
namespace {

std::atomic<bool> g_shutdown{false};

void on_signal(int) { g_shutdown.store(true); }

std::vector<std::string> split_commas(const std::string& s) {
  std::vector<std::string> out;
  std::stringstream ss(s);
  for (std::string part; std::getline(ss, part, ',');)
    if (!part.empty()) out.push_back(part);
  return out;
}

}  // namespace

Args parse_args(int argc, char** argv, const std::string& usage) {
  Args a;
  for (int i = 1; i < argc; ++i) {
    const std::string arg = argv[i];
    auto value = [&](const char* flag) -> std::string {
      if (i + 1 >= argc) throw std::invalid_argument(std::string(flag) + " needs a value\n" + usage);
      return argv[++i];
    };
    if (arg == "--help" || arg == "-h") {
      std::printf("%s\n", usage.c_str());
      std::exit(0);
    } else if (arg == "--profile") {
      a.profile = value("--profile");
    } else if (arg == "--set") {
      a.overrides.push_back(value("--set"));
    } else if (arg == "--domain") {
      a.overrides.push_back("dds.domain=" + value("--domain"));
    } else if (arg == "--robots") {
      a.robots = split_commas(value("--robots"));
    } else if (arg == "--duration") {
      const std::string v = value("--duration");
      char* end = nullptr;
      a.duration_s = std::strtod(v.c_str(), &end);
      if (*end != '\0' || a.duration_s < 0) throw std::invalid_argument("--duration: '" + v + "' is not a number of seconds >= 0");
    } else if (!arg.empty() && arg[0] == '-') {
      throw std::invalid_argument("unknown option '" + arg + "'\n" + usage);
    } else {
      a.positional.push_back(arg);
    }
  }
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
    return body();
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
