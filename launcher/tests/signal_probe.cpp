// launcher_signal_probe: a service's start-up as far as stop signals go, for
// launcher_stop_signals_test. It spends --startup-ms (a profile load, DDS set-up) before
// node::install_signal_handlers(), as every service does, then prints "ready" and runs until a
// stop: exit 0 after a SIGTERM/SIGINT it handled, 3 if none came within 60 s.
#include <chrono>
#include <cstdio>
#include <thread>

#include "system/node/node_main.h"

int main(int argc, char** argv) {
  return usar::node::run("probe", [&] {
    int startup_ms = 0;
    usar::cli::ArgParser parser("usage: launcher_signal_probe [--startup-ms MS]");
    parser.option("--startup-ms", "MS", "time spent before the signal handlers are installed", startup_ms);
    if (!parser.parse(argc, argv)) return 0;
    std::this_thread::sleep_for(std::chrono::milliseconds(startup_ms));
    usar::node::install_signal_handlers();
    std::puts("ready");
    std::fflush(stdout);
    return usar::node::wait_for_shutdown(60.0) ? 0 : 3;
  });
}
