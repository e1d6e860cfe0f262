// launcher_signal_probe: a service's start-up as far as stop signals go, for
// launcher_stop_signals_test. It spends --startup-ms (a profile load, DDS set-up) before
// node::install_signal_handlers(), as every service does, then prints "ready" and runs until a
// stop: exit 0 after a SIGTERM/SIGINT it handled, 3 if none came within 60 s. With --hang-at-stop
// it never exits after the stop (a service whose stop hangs), waiting in probe_hangs_at_its_stop().
#include <chrono>
#include <condition_variable>
#include <cstdio>
#include <mutex>
#include <thread>

#include "system/node/node_main.h"

// Not inlined, so that a backtrace names it.
__attribute__((noinline)) void probe_hangs_at_its_stop() {
  std::mutex m;
  std::condition_variable never;
  std::unique_lock<std::mutex> l(m);
  never.wait(l, [] { return false; });
}

int main(int argc, char** argv) {
  return usar::node::run("probe", [&] {
    int startup_ms = 0;
    bool hang = false;
    usar::cli::ArgParser parser("usage: launcher_signal_probe [--startup-ms MS] [--hang-at-stop]");
    parser.option("--startup-ms", "MS", "time spent before the signal handlers are installed", startup_ms);
    parser.flag("--hang-at-stop", "never exit after the stop", hang);
    if (!parser.parse(argc, argv)) return 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(startup_ms));
    usar::node::install_signal_handlers();
    std::puts("ready");
    std::fflush(stdout);
    const bool stopped = usar::node::wait_for_shutdown(60.0);
    if (stopped && hang) probe_hangs_at_its_stop();
    return stopped ? 0 : 3;
  });
}
