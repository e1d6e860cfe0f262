// bridge_load: end-to-end load benchmark of the HMI bridge.
//
//   bridge_load [--robots 100] [--clients 5] [--seconds 20] [--rate 10] [--cells 200] [--harness-nice N]
//               [--domain D] [--set key=value ...]   (profile overrides for usar_bridge)
//
// Starts usar_bridge (in a fresh working directory: its journal starts empty), publishes every robot's RobotStatus_ and a MapUpdate_
// (`--cells` cells) at `--rate` Hz over Fast DDS, and connects `--clients`
// WebSocket clients subscribed to both streams. Each status carries its send
// time; the clients measure publish -> WebSocket delivery, and a plain DDS
// subscriber in the same run measures publish -> DDS delivery (the baseline).
// The bridge's added latency is the difference. Also reports the bridge's CPU
// use (from /proc) and what each client received. Exit code 1 if any client
// received nothing.
//
// `--harness-nice N` runs this process (the publisher, the baseline reader and
// the clients) at nice N after starting the bridge at the caller's priority: on
// a small machine the load generator otherwise competes with the bridge for
// the same cores, as it would not if the robots and clients were elsewhere.
// The baseline reader runs at the same nice, so the floor is measured as the
// bridge's samples are published.
#include <sys/resource.h>
#include <unistd.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/mapPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <cerrno>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <fstream>
#include <mutex>
#include <nlohmann/json.hpp>
#include <sstream>
#include <thread>
#include <vector>

#include "bench/support/proc.h"
#include "bench/support/report.h"
#include "bench/support/run.h"
#include "bench/support/service.h"
#include "bench/support/stats.h"
#include "common/core/args.h"
#include "common/dds/cdr.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/process/child_process.h"
#include "hmi_bridge/tools/foxglove_ws_client.h"
#include "system/profile/profile.h"

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
namespace msg = usar_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;

namespace {

std::int64_t now_ns() { return std::chrono::duration_cast<std::chrono::nanoseconds>(Clock::now().time_since_epoch()).count(); }

struct Samples {
  std::mutex m;
  std::vector<double> us;
  std::vector<std::pair<int, double>> by_robot;  ///< (robot index, us): where in the burst the time goes
  std::vector<std::int64_t> at_ns;               ///< when each sample arrived (for BRIDGE_LOAD_DUMP)
  void add(double v, int robot = -1) {
    std::lock_guard<std::mutex> l(m);
    us.push_back(v);
    if (robot >= 0) by_robot.emplace_back(robot, v);
    at_ns.push_back(now_ns());
  }
};

int robot_index(const std::string& id) {
  const auto u = id.rfind('_');
  return u == std::string::npos ? -1 : std::atoi(id.c_str() + u + 1) - 1;
}

namespace bench = usar::bench;
using bench::cpu_seconds;

std::int64_t stamp_ns(const msg::RobotStatus_& s) { return usar::dds::from_msg(s.stamp()).ns; }

struct ClientStats {
  std::atomic<std::uint64_t> status{0}, maps{0};
};

void run_client(int port, std::atomic<bool>& measuring, std::atomic<bool>& done, Samples& lat, ClientStats& st) {
  try {
    net::io_context ioc;
    websocket::stream<tcp::socket> ws(ioc);
    tcp::resolver resolver(ioc);
    for (int attempt = 0;; ++attempt) {
      try {
        net::connect(ws.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
        break;
      } catch (const std::exception&) {
        if (attempt > 200) throw;
        std::this_thread::sleep_for(std::chrono::milliseconds(50));
      }
    }
    namespace fc = usar::bridge::foxglove_client;
    fc::handshake(ws, port);
    // Subscription 1: statuses, 2: map updates.
    fc::subscribe_topics(ws, {usar::dds::topic::kStatus, usar::dds::topic::kMapUpdates});
    beast::flat_buffer buf;
    msg::RobotStatus_ s;
    while (!done.load()) {
      ws.read(buf);
      const auto data = beast::buffers_to_string(buf.data());
      buf.consume(buf.size());
      const auto m = fc::message_data(ws.got_text(), data);
      if (!m) continue;
      if (m->subscription == 2) {
        ++st.maps;
        continue;
      }
      if (!usar::dds::from_cdr<msg::RobotStatus_PubSubType>(m->payload, s)) continue;
      ++st.status;
      if (measuring.load()) lat.add(static_cast<double>(now_ns() - stamp_ns(s)) / 1000.0, robot_index(s.robot_id()));
    }
    beast::error_code ec;
    ws.next_layer().close(ec);
  } catch (const std::exception& e) {
    if (!done.load()) std::fprintf(stderr, "client: %s\n", e.what());
  }
}

}  // namespace

int main(int argc, char** argv) {
  int robots = 100, clients = 5, seconds = 20, rate = 10, cells = 200, harness_nice = 0;
  bench::ServiceFlags flags;  // --domain, --set key=value (passed on to usar_bridge)
  usar::cli::ArgParser parser(
      "usage: bridge_load [--robots 100] [--clients 5] [--seconds 20] [--rate 10] [--cells 200] [--harness-nice N]\n"
      "                   [--domain D] [--set key=value ...]",
      "End-to-end load benchmark of the HMI bridge (usar_bridge on USAR_DOMAIN).");
  parser.option("--robots", "N", "robots publishing status and map updates", robots)
      .option("--clients", "N", "WebSocket clients", clients)
      .option("--seconds", "S", "seconds measured (after 3 s of warm-up)", seconds)
      .option("--rate", "HZ", "publishing rate", rate)
      .option("--cells", "N", "cells per map update", cells)
      .option("--harness-nice", "N", "nice value of this process (the load generator), not the bridge's", harness_nice);
  bench::add_service_flags(parser, flags, 90, "a profile override for usar_bridge");
  if (const auto exit_code = bench::parse_or_exit(parser, argc, argv)) return *exit_code;
  const int domain = flags.resolved_domain(90);
  const int port = 20000 + 2 * domain;

  std::vector<std::string> bridge_sets{"hmi.foxglove.port=" + std::to_string(port), "hmi.http.enabled=false",
                                       "world.robots=" + std::to_string(robots), "hmi.status_print_period_s=0"};
  bridge_sets.insert(bridge_sets.end(), flags.sets.begin(), flags.sets.end());
  usar::process::ChildProcess bridge_process = bench::start_service(
      {"usar_bridge", bench::profile_args("default", domain, bridge_sets), bench::fresh_run_dir("bridge_load-" + std::to_string(domain)), ""});
  const pid_t pid = bridge_process.pid();
  // Threads inherit the nice value of the thread that creates them: set before any is started.
  if (harness_nice != 0 && setpriority(PRIO_PROCESS, 0, harness_nice) != 0)
    std::fprintf(stderr, "bridge_load: could not set nice %d: %s\n", harness_nice, std::strerror(errno));

  usar::Profile profile = usar::load_profile("default", {"dds.domain=" + std::to_string(domain)});
  usar::dds::Participant pub(profile.dds, profile.qos, profile.time_scale(), "bridge_load_pub");
  usar::dds::Participant baseline_p(profile.dds, profile.qos, profile.time_scale(), "bridge_load_baseline");
  usar::dds::Writer<msg::RobotStatus_PubSubType> status_writer(pub, usar::dds::topic::kStatus);
  usar::dds::Writer<msg::MapUpdate_PubSubType> map_writer(pub, usar::dds::topic::kMapUpdates);
  std::atomic<bool> measuring{false}, done{false};
  Samples dds_lat, ws_lat;
  usar::dds::Reader<msg::RobotStatus_PubSubType>::Options o;
  o.on_sample = [&](const msg::RobotStatus_& s, const auto&) {
    if (measuring.load()) dds_lat.add(static_cast<double>(now_ns() - stamp_ns(s)) / 1000.0);
  };
  usar::dds::Reader<msg::RobotStatus_PubSubType> baseline(baseline_p, usar::dds::topic::kStatus, o);

  std::vector<ClientStats> stats(static_cast<std::size_t>(clients));
  std::vector<std::thread> threads;
  for (int c = 0; c < clients; ++c)
    threads.emplace_back(run_client, port, std::ref(measuring), std::ref(done), std::ref(ws_lat),
                         std::ref(stats[static_cast<std::size_t>(c)]));

  std::vector<msg::RobotStatus_> status(static_cast<std::size_t>(robots));
  std::vector<msg::MapUpdate_> maps(static_cast<std::size_t>(robots));
  for (int r = 0; r < robots; ++r) {
    auto& s = status[static_cast<std::size_t>(r)];
    s.robot_id("robot_" + std::to_string(r + 1));
    s.behaviour("explore");
    s.fsm_state("explore");
    s.schemas().resize(4);
    // The controller's map of a 20 m arena (2 cm cells); each update touches
    // `cells` cells of a 1 m square around the robot, as a scan would.
    auto& m = maps[static_cast<std::size_t>(r)];
    m.source(s.robot_id());
    m.info().resolution(0.02f);
    m.info().width(1000);
    m.info().height(1000);
    m.cells().resize(static_cast<std::size_t>(cells));
    m.values().resize(static_cast<std::size_t>(cells), 3);
  }
  std::uint32_t lcg = 12345;
  auto next_cell = [&lcg](int robot) {
    lcg = lcg * 1664525u + 1013904223u;
    const std::uint32_t x0 = static_cast<std::uint32_t>(robot % 19) * 50, y0 = static_cast<std::uint32_t>(robot / 19) * 50;
    return (y0 + (lcg >> 8) % 50) * 1000 + x0 + (lcg >> 20) % 50;
  };
  const auto start = Clock::now();
  const auto warmup = std::chrono::seconds(3);
  const auto period = std::chrono::nanoseconds(1000000000 / rate);
  double cpu0 = 0;
  auto t_measure = start;
  std::uint64_t tick = 0, tick_measure = 0;
  for (auto next = start; Clock::now() - start < warmup + std::chrono::seconds(seconds); next += period) {
    std::this_thread::sleep_until(next);
    if (!measuring.load() && Clock::now() - start >= warmup) {
      cpu0 = cpu_seconds(pid);
      tick_measure = tick;
      t_measure = Clock::now();
      measuring = true;
    }
    ++tick;
    for (int r = 0; r < robots; ++r) {
      auto& s = status[static_cast<std::size_t>(r)];
      s.tick(tick);
      const std::int64_t t = now_ns();
      s.stamp().sec_(static_cast<int32_t>(t / 1000000000));
      s.stamp().nanosec_(static_cast<uint32_t>(t % 1000000000));
      status_writer.write(s);
      auto& m = maps[static_cast<std::size_t>(r)];
      m.tick(tick);
      for (auto& c : m.cells()) c = next_cell(r);
      map_writer.write(m);
    }
  }
  measuring = false;
  const std::uint64_t published_measured = static_cast<std::uint64_t>(robots) * (tick - tick_measure);
  const double wall = std::chrono::duration<double>(Clock::now() - t_measure).count();
  const double cpu = cpu_seconds(pid) - cpu0;
  done = true;
  bridge_process.request_stop();  // its exit closes the clients' connections
  for (auto& t : threads) t.join();
  bridge_process.wait_or_kill(Clock::now() + std::chrono::seconds(10));

  std::vector<double> w, d;
  {
    std::lock_guard<std::mutex> l1(ws_lat.m), l2(dds_lat.m);
    w = ws_lat.us;
    d = dds_lat.us;
  }
  std::printf("bridge_load: %d robots, %d WebSocket clients, status + map update (%d cells) per robot at %d Hz, %.1f s measured%s\n",
              robots, clients, cells, rate, wall,
              harness_nice ? (", harness at nice " + std::to_string(harness_nice)).c_str() : "");
  bool all_received = true;
  for (int c = 0; c < clients; ++c) {
    std::printf("  client %d received %llu status, %llu map updates\n", c,
                static_cast<unsigned long long>(stats[static_cast<std::size_t>(c)].status.load()),
                static_cast<unsigned long long>(stats[static_cast<std::size_t>(c)].maps.load()));
    all_received = all_received && stats[static_cast<std::size_t>(c)].status.load() > 0;
  }
  bench::ResultTable table("latency", "us");
  table.add("dds", "DDS baseline (publish -> Fast DDS reader)", bench::summarize(d))
      .add("bridge", "through the bridge (publish -> WebSocket)", bench::summarize(w))
      .add_difference("added", "bridge's added latency (bridge - baseline)", "bridge", "dds")
      .add_ratio("ratio", "ratio bridge / baseline", "bridge", "dds");
  table.print();
  // Each tick publishes robot 1..N in order: the median by position shows what a burst costs.
  nlohmann::json quarters = nlohmann::json::array();
  {
    std::vector<std::vector<double>> pos(4);
    for (const auto& [r, v] : ws_lat.by_robot)
      if (r >= 0 && r < robots) pos[static_cast<std::size_t>(r * 4 / robots)].push_back(v);
    std::printf("  through the bridge by position in the burst (quarters): p50");
    for (const auto& q : pos) {
      quarters.push_back(bench::percentile(q, 0.5));
      std::printf(" %8.1f", quarters.back().get<double>());
    }
    std::printf(" us\n");
  }
  if (const char* dump = std::getenv("BRIDGE_LOAD_DUMP")) {
    // arrival time (ns), robot index, latency (us) of every status received through the bridge
    if (FILE* f = std::fopen(dump, "w")) {
      for (std::size_t i = 0; i < ws_lat.by_robot.size(); ++i)
        std::fprintf(f, "%lld %d %.1f\n", static_cast<long long>(ws_lat.at_ns[i]), ws_lat.by_robot[i].first,
                     ws_lat.by_robot[i].second);
      std::fclose(f);
    }
  }
  const double received_percent = published_measured ? 100.0 * static_cast<double>(w.size()) /
                                                           static_cast<double>(clients) /
                                                           static_cast<double>(published_measured)
                                                     : 0.0;
  std::printf("  status received per client while measuring: %.2f %% of the %llu published (window edges shift a few)\n",
              received_percent, static_cast<unsigned long long>(published_measured));
  std::printf("  bridge CPU: %.1f %% of one core\n", 100.0 * cpu / wall);
  nlohmann::json per_client = nlohmann::json::array();
  for (const auto& c : stats) per_client.push_back({{"status", c.status.load()}, {"map_updates", c.maps.load()}});
  bench::print_result_line("bridge_load", {{"robots", robots},
                                           {"clients", per_client},
                                           {"rate_hz", rate},
                                           {"cells", cells},
                                           {"measured_s", wall},
                                           {"table", table.json()},
                                           {"burst_quarters_p50_us", quarters},
                                           {"status_received_percent", received_percent},
                                           {"bridge_cpu_percent", 100.0 * cpu / wall}});
  return all_received ? 0 : 1;
}
