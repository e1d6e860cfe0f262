#include "system/node/node_main.h"

#include <malloc.h>
#include <pthread.h>
#include <signal.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <condition_variable>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <fstream>
#include <mutex>
#include <optional>
#include <stdexcept>
#include <string>
#include <thread>

#include "common/config/yaml_reader.h"
#include "common/core/log.h"

namespace usar::node {
namespace {

std::atomic<bool> g_shutdown{false};

void on_signal(int) { g_shutdown.store(true); }

/// USAR_HEAP_STATS_S=S (a diagnostic, docs/reliability.md "Soak"): every S wall seconds one log
/// line with glibc's heap figures (mallinfo2(), malloc_info()) beside the process's RSS, so that
/// heap growth (in use) can be told from memory the allocator keeps (free in its arenas). With
/// USAR_HEAP_TRIM=1, malloc_trim(0) after each line (what returning that memory would give).
class HeapStats {
 public:
  HeapStats(const char* component, double period_s, bool trim)
      : component_(component), period_s_(period_s), trim_(trim) {
    thread_ = std::thread([this] { loop(); });
  }
  ~HeapStats() {
    {
      std::lock_guard<std::mutex> l(mutex_);
      stop_ = true;
    }
    cv_.notify_all();
    thread_.join();
  }
  HeapStats(const HeapStats&) = delete;
  HeapStats& operator=(const HeapStats&) = delete;

 private:
  void loop() {
    std::unique_lock<std::mutex> l(mutex_);
    while (!cv_.wait_for(l, std::chrono::duration<double>(period_s_), [this] { return stop_; })) {
      sample();
      if (trim_) malloc_trim(0);
    }
  }
  void sample() const {
    const struct mallinfo2 m = mallinfo2();
    // malloc_info(): one <heap nr=...> element per arena.
    char* text = nullptr;
    std::size_t size = 0;
    int arenas = 0;
    if (FILE* f = open_memstream(&text, &size)) {
      malloc_info(0, f);
      std::fclose(f);
      for (const char* p = text; p != nullptr && (p = std::strstr(p, "<heap nr=")) != nullptr; ++p) ++arenas;
      std::free(text);
    }
    long rss_pages = 0, total_pages = 0;
    std::ifstream("/proc/self/statm") >> total_pages >> rss_pages;
    const auto kib = [](std::size_t b) { return std::to_string(b / 1024); };
    log::info(component_) << "heap: rss " << kib(static_cast<std::size_t>(rss_pages) * static_cast<std::size_t>(sysconf(_SC_PAGESIZE)))
                          << " KiB, in use " << kib(m.uordblks + m.hblkhd) << " KiB (mmapped " << kib(m.hblkhd)
                          << "), free in arenas " << kib(m.fordblks) << " KiB (trimmable at the top " << kib(m.keepcost)
                          << "), arenas " << arenas << " holding " << kib(m.arena) << " KiB";
  }

  const char* component_;
  double period_s_;
  bool trim_;
  std::mutex mutex_;
  std::condition_variable cv_;
  bool stop_ = false;
  std::thread thread_;
};

/// USAR_HEAP_STATS_S, if set: the period of HeapStats (> 0 s); throws naming the value otherwise.
std::optional<double> heap_stats_period() {
  const char* v = std::getenv("USAR_HEAP_STATS_S");
  if (v == nullptr || *v == '\0') return std::nullopt;
  double s = 0.0;
  try {
    s = cli::to_double(v);
  } catch (const std::invalid_argument&) {
  }
  if (!(s > 0.0))
    throw std::invalid_argument(std::string("USAR_HEAP_STATS_S='") + v + "': expected seconds > 0 between heap reports");
  return s;
}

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
  // A launcher starts services with these blocked (ChildOptions::block_stop_signals), so that a
  // stop sent before this point waits for the handlers: one sent meanwhile is delivered now.
  sigset_t stop;
  sigemptyset(&stop);
  sigaddset(&stop, SIGINT);
  sigaddset(&stop, SIGTERM);
  pthread_sigmask(SIG_UNBLOCK, &stop, nullptr);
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
    std::optional<HeapStats> heap_stats;
    if (const auto period = heap_stats_period()) {
      const char* trim = std::getenv("USAR_HEAP_TRIM");
      heap_stats.emplace(component, *period, trim != nullptr && std::string(trim) == "1");
    }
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
