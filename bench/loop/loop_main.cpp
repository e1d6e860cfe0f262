// loop: the sensor-to-command loop in real time against raw DDS (issue 20, item 5).
//
//   loop [--robots 3] [--seconds 10] [--per-process K] [--domain N] [--no-ddsperf] [--set key=value]...
//
// Three phases on one DDS domain (--domain, else USAR_DOMAIN, else 192), one after the other:
//  1. system: usar_sim (with --loop-probe) and usar_controller process(es) of the default profile
//     for N robots (K robots per process; the launcher's plan_processes, without intervention and
//     bridge). Per sensor frame, at the sim: frame written -> the first velocity command
//     answering its tick (VelocityCommand_.tick) read. Once every robot has answered, S seconds.
//  2. raw Fast DDS ping-pong: this process writes one SensorFrame_ per robot per tick period (a
//     frame the sim wrote in phase 1: the same size) on rt/usar/sensors, echo processes (this
//     program with --echo, the same robots per process as the controllers, key-filtered like
//     them) answer each in the reader's listener with a VelocityCommand_ on rt/usar/cmd_vel; the
//     same topics, types and QoS roles (the topic table), S seconds.
//  3. Cyclone ddsperf ping / pong (if installed): one ping per frame, the frame's size both ways.
// Prints a table (p50/p99/max in ms, the ratios) and `result ...` lines to parse. Exit 1 if a
// phase gathered no samples or a process failed. Logs in $TMPDIR/loop-<domain>-*.log.
#include <sys/types.h>
#include <unistd.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/sensorsPubSubTypes.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <memory>
#include <mutex>
#include <optional>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bench/support/memory_guard.h"
#include "bench/support/proc.h"
#include "bench/support/report.h"
#include "bench/support/run.h"
#include "bench/support/service.h"
#include "bench/support/stats.h"
#include "common/core/args.h"
#include "common/dds/endpoint.h"
#include "common/process/child_process.h"
#include "launcher/process_plan.h"
#include "robot_controller/node/wake.h"
#include "sim_service/core/loop_probe.h"
#include "system/node/node_main.h"
#include "system/profile/profile.h"

namespace msg = usar_msgs::msg::dds_;
namespace bench = usar::bench;
namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;

namespace {

constexpr int kDefaultDomain = 92;  // not a running system's (0); `flood` uses 91
constexpr auto kEventDeadline = 60s;  // bounds a failure only (start-up of 100 robots on a loaded machine)

bench::Summary summary_ms(const std::vector<double>& us) { return bench::summarize(bench::scaled(us, 1e-3)); }

std::string tmp_dir() {
  const char* t = std::getenv("TMPDIR");
  return t ? t : "/tmp";
}

// `cmd` (its program from `bin`; `bin` empty: from PATH), its output into `log`.
std::unique_ptr<usar::process::ChildProcess> spawn(const std::vector<std::string>& cmd, const std::string& log,
                                                   const fs::path& bin) {
  const bench::Service s{cmd.front(), {cmd.begin() + 1, cmd.end()}, {}, log};
  return std::make_unique<usar::process::ChildProcess>(bench::service_options(s, bin));
}

// Every robot's first command tick seen, and the newest tick (phase 1's window, from a reader of
// rt/usar/cmd_vel beside the sim's: it stands in for the intervention service's).
struct CommandWatch {
  std::mutex m;
  std::condition_variable cv;
  std::vector<std::string> ids;
  std::vector<bool> seen;
  std::size_t seen_count = 0;
  usar::Tick newest = 0;

  void on(const msg::VelocityCommand_& c) {
    std::lock_guard<std::mutex> l(m);
    newest = std::max(newest, c.tick());
    const auto it = std::find(ids.begin(), ids.end(), c.robot_id());
    if (it == ids.end()) return;
    const auto i = static_cast<std::size_t>(it - ids.begin());
    if (!seen[i]) {
      seen[i] = true;
      ++seen_count;
      cv.notify_all();
    }
  }
  bool wait_all(Clock::time_point deadline) {
    std::unique_lock<std::mutex> l(m);
    return cv.wait_until(l, deadline, [&] { return seen_count == ids.size(); });
  }
  usar::Tick newest_tick() {
    std::lock_guard<std::mutex> l(m);
    return newest;
  }
};

// The sim's --loop-probe CSV, samples of ticks in (from, to].
std::vector<double> read_probe(const std::string& path, usar::Tick from, usar::Tick to) {
  std::ifstream f(path);
  std::string line;
  std::vector<double> us;
  std::getline(f, line);  // header
  while (std::getline(f, line)) {
    std::istringstream in(line);
    std::string robot, tick, lat;
    if (!std::getline(in, robot, ',') || !std::getline(in, tick, ',') || !std::getline(in, lat)) continue;
    const usar::Tick k = std::stoull(tick);
    if (k > from && k <= to) us.push_back(std::stod(lat));
  }
  return us;
}

// ddsperf's per-second lines: "... size S mean Xus min Xus 50% Xus 90% Xus 99% Xus max Xus cnt N".
struct DdsperfSummary {
  std::size_t windows = 0, count = 0;
  double p50_median = 0, p99_max = 0, max = 0;  // ms
};

DdsperfSummary parse_ddsperf(const std::string& path) {
  std::ifstream f(path);
  std::string line;
  std::vector<double> p50s;
  DdsperfSummary s;
  auto value = [](const std::string& l, const std::string& key) -> std::optional<double> {
    const auto at = l.find(" " + key + " ");
    if (at == std::string::npos) return std::nullopt;
    return std::strtod(l.c_str() + at + key.size() + 2, nullptr);
  };
  while (std::getline(f, line)) {
    const auto p50 = value(line, "50%"), p99 = value(line, "99%"), mx = value(line, "max"), cnt = value(line, "cnt");
    if (!p50 || !p99 || !mx || !cnt) continue;
    ++s.windows;
    s.count += static_cast<std::size_t>(*cnt);
    p50s.push_back(*p50 / 1000.0);
    s.p99_max = std::max(s.p99_max, *p99 / 1000.0);
    s.max = std::max(s.max, *mx / 1000.0);
  }
  s.p50_median = bench::percentile(p50s, 0.5);
  return s;
}

// --echo: answers every frame of its robots with a command for the frame's tick, in the listener.
// `thread`: the listener only wakes a thread that takes the frames and answers (the controller's
// Wake and loop shape, robot_controller/node/controller_node.cpp).
int run_echo(const usar::Profile& profile, const std::vector<std::string>& robots, bool thread) {
  usar::node::install_signal_handlers();
  usar::dds::Participant p(profile.dds, profile.qos, profile.time_scale(), "loop_echo");
  usar::dds::Writer<msg::VelocityCommand_PubSubType> writer(p, usar::dds::topic::kCmdVel);
  msg::VelocityCommand_ cmd;
  usar::dds::Reader<msg::SensorFrame_PubSubType>::Options o;
  o.keys = robots;
  auto answer = [&](const msg::SensorFrame_& f) {
    cmd.robot_id(f.robot_id());
    cmd.tick(f.tick());
    cmd.stamp(f.stamp());
    writer.write(cmd);
  };
  usar::controller::Wake wake;
  if (thread)
    o.on_data_ready = [&] { wake.notify(); };
  else
    o.on_sample = [&](const msg::SensorFrame_& f, const auto&) { answer(f); };
  usar::dds::Reader<msg::SensorFrame_PubSubType> reader(p, usar::dds::topic::kSensors, o);
  if (!thread) {
    usar::node::wait_for_shutdown(0.0);
    return 0;
  }
  msg::SensorFrame_ f;
  usar::dds::Reader<msg::SensorFrame_PubSubType>::Info info;
  while (!usar::node::shutdown_requested()) {
    wake.wait(std::chrono::milliseconds(50));
    while (reader.take_next(f, info)) answer(f);
  }
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  int robots = 3, per_process = 0;
  double seconds = 10.0;
  bool no_ddsperf = false, echo_thread = false;
  std::string echo;
  bench::ServiceFlags flags;  // --domain, --set
  usar::cli::ArgParser parser(
      "usage: loop [--robots 3] [--seconds 10] [--per-process K] [--domain N] [--no-ddsperf] [--set key=value]...",
      "The sensor-to-command loop (sim -> controller -> sim) in real time against a raw Fast DDS ping-pong\n"
      "of the same sizes and QoS, and Cyclone's ddsperf.");
  parser.option("--robots", "N", "robots (world.robots)", robots)
      .option("--seconds", "S", "measured seconds of each phase", seconds)
      .option("--per-process", "K", "robots per controller process (default: 1 up to 10 robots, else 50)", per_process)
      .flag("--no-ddsperf", "skip the Cyclone ddsperf phase", no_ddsperf)
      .option("--echo", "a,b,c", "(internal) the ping-pong's echo for these robots", echo)
      .flag("--echo-thread", "(internal) the echo answers from a thread the listener wakes", echo_thread);
  bench::add_service_flags(parser, flags, kDefaultDomain, "a profile override for every process");
  if (const auto exit_code = bench::parse_or_exit(parser, argc, argv, [&] {
        if (robots < 1) throw usar::cli::UsageError("--robots must be >= 1, got " + std::to_string(robots));
        if (!(seconds > 0)) throw usar::cli::UsageError("--seconds must be > 0");
      }))
    return *exit_code;
  const int domain = flags.resolved_domain(kDefaultDomain);
  const std::vector<std::string>& sets = flags.sets;
  if (per_process <= 0) per_process = robots <= 10 ? 1 : 50;
  if (echo.empty()) {
    // The sim, this bench and its echo processes (one per controller process, after the system): 200 MiB.
    const int processes = (robots + per_process - 1) / per_process;
    const std::string why = bench::memory_refusal(
        std::to_string(robots) + " robots in " + std::to_string(processes) + " controller processes",
        bench::expected_rss(robots, processes, 200ull << 20),
        "3 MiB per robot, 60 MiB per controller process, 200 MiB for the rest", bench::mem_available(),
        "use fewer robots");
    if (!why.empty()) {
      std::fprintf(stderr, "loop: refused: %s\n", why.c_str());
      return 2;
    }
  }
  std::vector<std::string> overrides{"dds.domain=" + std::to_string(domain), "world.robots=" + std::to_string(robots),
                                     "controller.robots_per_process=" + std::to_string(per_process),
                                     "launch.intervention=false", "launch.bridge=false"};
  if (robots > 10) {  // the arena grows with the fleet: 63 m at 100 robots (docs/performance.md)
    const std::string side = std::to_string(static_cast<int>(std::lround(6.3 * std::sqrt(robots))));
    overrides.push_back("world.generator.width_m=" + side);
    overrides.push_back("world.generator.height_m=" + side);
  }
  overrides.insert(overrides.end(), sets.begin(), sets.end());

  try {
    const usar::Profile profile = usar::load_profile("default", overrides);
    if (!echo.empty()) return run_echo(profile, usar::cli::split_list(echo), echo_thread);
    if (profile.sim.clock.mode != usar::sim::ClockMode::kRealTime)
      throw std::runtime_error("the loop is measured in real time (sim.clock.mode: real_time)");
    const fs::path bin = bench::build_dir() / "bin";
    const std::string log = tmp_dir() + "/loop-" + std::to_string(domain) + "-";
    const std::vector<std::string> ids = profile.robot_ids();
    const auto period = std::chrono::duration_cast<Clock::duration>(
        std::chrono::duration<double>(profile.sim.clock.tick_s / profile.sim.clock.speed));
    const auto measured = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(seconds));
    const std::string load_before = bench::load_average();

    // ---- 1. the system ----
    const auto plan = usar::launch::plan_processes(profile, "default", overrides);
    if (plan.empty() || plan.front().program != "usar_sim") throw std::runtime_error("the process plan does not start with the sim");
    const std::string probe_csv = log + "probe.csv";
    fs::remove(probe_csv);
    std::vector<std::unique_ptr<usar::process::ChildProcess>> system;
    std::vector<std::vector<std::string>> groups;  // the controllers' robots, for the echo processes
    for (const auto& spec : plan) {
      std::vector<std::string> cmd{spec.program};
      cmd.insert(cmd.end(), spec.args.begin(), spec.args.end());
      if (spec.program == "usar_sim") cmd.insert(cmd.end(), {"--loop-probe", probe_csv});
      if (spec.program == "usar_controller") groups.push_back(spec.robots);
      system.push_back(spawn(cmd, log + spec.name + ".log", bin));
    }
    usar::dds::Participant bench_p(profile.dds, profile.qos, profile.time_scale(), "loop_bench");
    CommandWatch watch;
    watch.ids = ids;
    watch.seen.assign(ids.size(), false);
    usar::dds::Reader<msg::VelocityCommand_PubSubType>::Options wo;
    wo.on_sample = [&](const msg::VelocityCommand_& c, const auto&) { watch.on(c); };
    std::optional<usar::dds::Reader<msg::VelocityCommand_PubSubType>> cmd_watch;
    cmd_watch.emplace(bench_p, usar::dds::topic::kCmdVel, wo);
    if (!watch.wait_all(Clock::now() + kEventDeadline)) {
      std::fprintf(stderr, "loop: not every robot answered within %lld s (logs in %s*.log)\n",
                   static_cast<long long>(std::chrono::seconds(kEventDeadline).count()), log.c_str());
      return 1;
    }
    // A second of warm-up (the controllers' first ticks: maps, first plans), then the window.
    std::this_thread::sleep_for(1s);
    const usar::Tick from = watch.newest_tick();
    std::vector<double> cpu0;
    for (const auto& c : system) cpu0.push_back(bench::cpu_seconds(c->pid()));
    const auto window_start = Clock::now();
    std::this_thread::sleep_for(measured);
    const usar::Tick to = watch.newest_tick();
    // CPU per robot and tick in the window: the sim's (every robot) and the controllers' (their robots).
    const double window_s = std::chrono::duration<double>(Clock::now() - window_start).count();
    const double ticks = static_cast<double>(to - from);
    double sim_cpu = 0, ctl_cpu = 0;
    for (std::size_t i = 0; i < system.size(); ++i) {
      const double used = bench::cpu_seconds(system[i]->pid()) - cpu0[i];
      (plan[i].program == "usar_sim" ? sim_cpu : ctl_cpu) += used;
    }
    // One of robot_1's frames as the sim writes it now: the ping-pong's payload.
    msg::SensorFrame_ sample_frame;
    {
      std::mutex m;
      std::condition_variable cv;
      bool got = false;
      usar::dds::Reader<msg::SensorFrame_PubSubType>::Options fo;
      fo.keys = {ids.front()};
      fo.on_sample = [&](const msg::SensorFrame_& f, const auto&) {
        std::lock_guard<std::mutex> l(m);
        if (!got) sample_frame = f;
        got = true;
        cv.notify_all();
      };
      usar::dds::Reader<msg::SensorFrame_PubSubType> frames(bench_p, usar::dds::topic::kSensors, fo);
      std::unique_lock<std::mutex> l(m);
      if (!cv.wait_until(l, Clock::now() + kEventDeadline, [&] { return got; })) {
        std::fprintf(stderr, "loop: no sensor frame of %s\n", ids.front().c_str());
        return 1;
      }
    }
    cmd_watch.reset();
    // The controllers first, then the sim (it writes the probe's CSV on its way out).
    for (std::size_t i = system.size(); i-- > 1;) system[i]->stop(5s);
    system.front()->stop(10s);
    const auto sim_status = system.front()->exit_status();
    if (!sim_status || !sim_status->clean()) {
      std::fprintf(stderr, "loop: usar_sim %s (log %ssim.log)\n",
                   sim_status ? sim_status->describe().c_str() : "did not stop", log.c_str());
      return 1;
    }
    const bench::Summary sys = summary_ms(read_probe(probe_csv, from, to));
    msg::SensorFrame_PubSubType frame_type;
    msg::VelocityCommand_PubSubType cmd_type;
    msg::VelocityCommand_ sample_cmd;
    sample_cmd.robot_id(ids.front());
    const std::uint32_t frame_bytes = frame_type.getSerializedSizeProvider(&sample_frame)();
    const std::uint32_t cmd_bytes = cmd_type.getSerializedSizeProvider(&sample_cmd)();
    const std::string load_system = bench::load_average();

    // ---- 2. raw Fast DDS ping-pong, the same topics, sizes and QoS ----
    // `hop`: the echo answers from its own thread woken by the listener (the controller's Wake),
    // as the controller does; otherwise in the listener itself (the floor).
    auto ping_pong = [&](bool hop) -> std::optional<std::vector<double>> {
    std::vector<std::unique_ptr<usar::process::ChildProcess>> echoes;
    for (std::size_t g = 0; g < groups.size(); ++g) {
      std::string list;
      for (const auto& r : groups[g]) list += (list.empty() ? "" : ",") + r;
      std::vector<std::string> cmd{fs::read_symlink("/proc/self/exe").string(), "--robots", std::to_string(robots),
                                   "--per-process", std::to_string(per_process), "--domain", std::to_string(domain),
                                   "--echo", list};
      if (hop) cmd.push_back("--echo-thread");
      for (const auto& s : sets) cmd.insert(cmd.end(), {"--set", s});
      echoes.push_back(spawn(cmd, log + "echo-" + std::to_string(g + 1) + (hop ? "-thread" : "") + ".log", bin));
    }
    std::vector<double> raw_us;
    {
      std::mutex m;
      std::condition_variable cv;
      usar::sim::LoopProbe probe(ids.size());
      std::vector<bool> answered(ids.size(), false);
      std::size_t answered_count = 0;
      auto index_of = [&](const std::string& id) {
        return static_cast<std::size_t>(std::find(ids.begin(), ids.end(), id) - ids.begin());
      };
      usar::dds::Participant ping_p(profile.dds, profile.qos, profile.time_scale(), "loop_ping");
      usar::dds::Writer<msg::SensorFrame_PubSubType> ping(ping_p, usar::dds::topic::kSensors);
      usar::dds::Reader<msg::VelocityCommand_PubSubType>::Options po;
      po.on_sample = [&](const msg::VelocityCommand_& c, const auto&) {
        const auto at = Clock::now();
        const std::size_t i = index_of(c.robot_id());
        std::lock_guard<std::mutex> l(m);
        probe.command_read(i, c.tick(), at);
        if (i < answered.size() && !answered[i]) {
          answered[i] = true;
          ++answered_count;
          cv.notify_all();
        }
      };
      usar::dds::Reader<msg::VelocityCommand_PubSubType> pong(ping_p, usar::dds::topic::kCmdVel, po);
      msg::SensorFrame_ f = sample_frame;
      usar::Tick k = 0;
      auto write_tick = [&] {
        ++k;
        for (std::size_t i = 0; i < ids.size(); ++i) {
          f.robot_id(ids[i]);
          f.tick(k);
          {
            std::lock_guard<std::mutex> l(m);
            probe.frame_written(i, k, Clock::now());
          }
          ping.write(f);
        }
      };
      // Until every echo answers (discovery), a tick per period; then the measured ticks.
      const auto give_up = Clock::now() + kEventDeadline;
      auto next = Clock::now();
      for (bool all = false; !all;) {
        write_tick();
        next += period;
        std::unique_lock<std::mutex> l(m);
        all = cv.wait_until(l, next, [&] { return answered_count == ids.size(); });
        if (!all && Clock::now() > give_up) {
          std::fprintf(stderr, "loop: the echo processes did not answer (logs in %secho-*.log)\n", log.c_str());
          return std::nullopt;
        }
      }
      const usar::Tick raw_from = k + 10;  // a second of warm-up, as for the system
      const auto end = Clock::now() + 1s + measured;
      std::this_thread::sleep_until(next);
      for (next = Clock::now(); next < end; next += period) {
        write_tick();
        std::this_thread::sleep_until(next + period);
      }
      std::this_thread::sleep_for(200ms);  // the last tick's answers (or they count as lost)
      std::lock_guard<std::mutex> l(m);
      for (const auto& s : probe.samples())
        if (s.tick > raw_from) raw_us.push_back(s.latency_us);
    }
    for (auto& e : echoes) e->stop(5s);
    return raw_us;
    };
    const auto raw_us = ping_pong(false);
    const auto hop_us = raw_us ? ping_pong(true) : std::nullopt;
    if (!raw_us || !hop_us) return 1;
    const bench::Summary raw = summary_ms(*raw_us), hop = summary_ms(*hop_us);
    const std::string load_raw = bench::load_average();

    // ---- 3. Cyclone ddsperf ----
    std::optional<DdsperfSummary> perf;
    const bool have_ddsperf = !no_ddsperf && std::system("command -v ddsperf > /dev/null 2>&1") == 0;
    if (have_ddsperf) {
      const std::string secs = std::to_string(static_cast<int>(std::ceil(seconds)) + 2);
      const std::string rate = std::to_string(static_cast<int>(std::lround(
                                   static_cast<double>(ids.size()) / std::chrono::duration<double>(period).count()))) +
                               "Hz";
      auto pong_p = spawn({"ddsperf", "-i", std::to_string(domain), "-D", secs, "pong"}, log + "ddsperf-pong.log", {});
      auto ping_p = spawn({"ddsperf", "-i", std::to_string(domain), "-D", secs, "ping", rate, "size",
                           std::to_string(frame_bytes)},
                          log + "ddsperf-ping.log", {});
      ping_p->wait(std::chrono::seconds(std::stoi(secs) + 30));
      pong_p->stop(5s);
      ping_p->stop(5s);
      perf = parse_ddsperf(log + "ddsperf-ping.log");
    }

    std::printf("loop: %d robots, %zu controller process(es), %.0f s per phase, domain %d\n", robots, groups.size(),
                seconds, domain);
    std::printf("  sensor frame %u B serialized (%s's, %zu beams, %zu blobs, %zu fiducials), command %u B\n",
                frame_bytes, ids.front().c_str(), sample_frame.laser().ranges().size(), sample_frame.blobs().size(),
                sample_frame.fiducials().size(), cmd_bytes);
    std::printf("  load average (1/5/15 min): %s before, %s after the system, %s after the ping-pong\n",
                load_before.c_str(), load_system.c_str(), load_raw.c_str());
    if (ticks > 0)
      std::printf("  CPU in the system's window (%.1f s, %.0f ticks): sim %.0f %% of a core (%.0f us per robot-tick), "
                  "controllers %.0f %% (%.0f us per robot-tick; a process of K robots works through its frames in turn)\n",
                  window_s, ticks, 100.0 * sim_cpu / window_s, 1e6 * sim_cpu / (ticks * robots),
                  100.0 * ctl_cpu / window_s, 1e6 * ctl_cpu / (ticks * robots));
    bench::ResultTable table("round trip", "ms");
    table.add("system", "system: frame written -> its command read (sim)", sys)
        .add("raw", "raw Fast DDS ping-pong (same sizes, QoS)", raw)
        .add("raw_thread", "  the same, answered from a woken thread", hop);
    if (perf)
      table.add("ddsperf", "Cyclone ddsperf ping-pong (frame size both ways)",
                {perf->count, perf->p50_median, perf->p99_max, perf->max},
                "(median of per-second p50, largest per-second p99)");
    table.add_ratio("ratio", "ratio system / raw Fast DDS", "system", "raw")
        .add_ratio("ratio_thread", "ratio system / raw, answered from a woken thread", "system", "raw_thread");
    std::printf("\n");
    table.print();
    if (!perf)
      std::printf("  Cyclone ddsperf: %s\n", no_ddsperf ? "skipped (--no-ddsperf)" : "not installed (cyclonedds-tools)");
    std::printf("\n");
    nlohmann::json result{{"robots", robots},
                          {"controller_processes", groups.size()},
                          {"seconds", seconds},
                          {"frame_bytes", frame_bytes},
                          {"command_bytes", cmd_bytes},
                          {"table", table.json()}};
    if (ticks > 0)
      result["cpu_us_per_robot_tick"] = {{"sim", 1e6 * sim_cpu / (ticks * robots)},
                                         {"controllers", 1e6 * ctl_cpu / (ticks * robots)}};
    bench::print_result_line("loop", result);
    if (sys.n == 0 || raw.n == 0 || hop.n == 0 || (perf && perf->count == 0)) {
      std::fprintf(stderr, "loop: a phase gathered no samples (logs in %s*.log)\n", log.c_str());
      return 1;
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "loop: %s\n", e.what());
    return 1;
  }
}
