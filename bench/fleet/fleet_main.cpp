// fleet: `./usar bench fleet --robots N [--seconds S]`, the whole system at fleet scale.
//
// Starts usar_launch on the default profile in real time, on a generated world sized for N
// robots (bench/fleet/core/fleet_plan.h), in a fresh working directory (a new mission), with
// one WebSocket client subscribed to the bridge's rt/usar/fleet and rt/usar/merged_map
// channels and one passive DDS participant reading every topic. Once every robot's commands
// reach the sim and a warm-up has passed, it measures for S seconds and prints, per process,
// CPU % and peak/end RSS (/proc), the busiest threads (the profile), the sim's real-time
// factor, command deadlines missed, alert latency and bytes per robot per second; the last
// line is the same as JSON ("fleet-result: {...}"). See docs/performance.md.
#include <unistd.h>
#include <fastdds/dds/domain/DomainParticipantFactory.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>
#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <filesystem>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <set>
#include <string>
#include <thread>
#include <vector>

#include "bench/fleet/core/alert_latency.h"
#include "bench/fleet/core/fleet_plan.h"
#include "bench/fleet/core/stream_figures.h"
#include "bench/support/proc.h"
#include "bench/support/report.h"
#include "bench/support/run.h"
#include "bench/support/service.h"
#include "bench/support/stats.h"
#include "common/core/args.h"
#include "common/core/progress.h"
#include "common/dds/candidates_batch.h"
#include "common/dds/convert.h"
#include "common/dds/qos.h"
#include "common/dds/topics.h"
#include "common/process/child_process.h"
#include "hmi_bridge/tools/foxglove_ws_client.h"
#include "recorder/node/dds_types.h"
#include "system/profile/profile.h"

namespace {

namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
namespace msg = usar_msgs::msg::dds_;
namespace fleet = usar::bench::fleet;
using Clock = std::chrono::steady_clock;
namespace bench = usar::bench;

double seconds_since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

template <class PubSubT>
bool decode(const std::string& cdr, typename PubSubT::type& out) {
  PubSubT type;
  eprosima::fastrtps::rtps::SerializedPayload_t p(static_cast<std::uint32_t>(cdr.size()));
  std::memcpy(p.data, cdr.data(), cdr.size());
  p.length = static_cast<std::uint32_t>(cdr.size());
  return type.deserialize(&p, &out);
}

/// Every reader and writer of the system, per topic, as discovery announces them to a participant
/// of its own (the passive reader's endpoints, `ignore`, left out): who each stream reaches.
class EndpointCount : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  EndpointCount(const usar::DdsConfig& dds, int domain) {
    participant_ = eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->create_participant(
        domain, usar::dds::participant_qos(dds, "usar_fleet_bench_discovery"), this,
        eprosima::fastdds::dds::StatusMask::none());
    if (participant_ == nullptr) throw std::runtime_error("fleet: cannot create the discovery participant");
  }
  ~EndpointCount() override {
    participant_->set_listener(nullptr);
    eprosima::fastdds::dds::DomainParticipantFactory::get_instance()->delete_participant(participant_);
  }
  EndpointCount(const EndpointCount&) = delete;
  EndpointCount& operator=(const EndpointCount&) = delete;

  void ignore(const eprosima::fastrtps::rtps::GuidPrefix_t& prefix) {
    std::lock_guard<std::mutex> l(m_);
    ignored_ = prefix;
  }
  /// Per topic: writers, unfiltered readers, filtered readers, now.
  std::map<std::string, usar::bench::fleet::StreamEndpoints> snapshot() {
    std::lock_guard<std::mutex> l(m_);
    std::map<std::string, usar::bench::fleet::StreamEndpoints> out;
    for (const auto& [g, t] : writers_) ++out[t].writers;
    for (const auto& [g, r] : readers_) ++(r.second ? out[r.first].filtered_readers : out[r.first].readers);
    return out;
  }

  void on_subscriber_discovery(eprosima::fastdds::dds::DomainParticipant*,
                               eprosima::fastrtps::rtps::ReaderDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ReaderDiscoveryInfo;
    track(readers_, info.info.guid(), info.status == S::DISCOVERED_READER || info.status == S::CHANGED_QOS_READER,
          std::make_pair(info.info.topicName().to_string(), info.info.content_filter().filter_class_name.size() > 0));
  }
  void on_publisher_discovery(eprosima::fastdds::dds::DomainParticipant*,
                              eprosima::fastrtps::rtps::WriterDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::WriterDiscoveryInfo;
    track(writers_, info.info.guid(), info.status == S::DISCOVERED_WRITER || info.status == S::CHANGED_QOS_WRITER,
          info.info.topicName().to_string());
  }

 private:
  // An endpoint discovered or changed (`present`: kept with `value`) or gone, unless it is the
  // passive reader's.
  template <class Value>
  void track(std::map<eprosima::fastrtps::rtps::GUID_t, Value>& table, const eprosima::fastrtps::rtps::GUID_t& guid,
             bool present, Value value) {
    std::lock_guard<std::mutex> l(m_);
    if (guid.guidPrefix == ignored_) return;
    if (present)
      table[guid] = std::move(value);
    else
      table.erase(guid);
  }

  eprosima::fastdds::dds::DomainParticipant* participant_ = nullptr;
  std::mutex m_;
  eprosima::fastrtps::rtps::GuidPrefix_t ignored_;
  std::map<eprosima::fastrtps::rtps::GUID_t, std::pair<std::string, bool>> readers_;  ///< topic, filtered
  std::map<eprosima::fastrtps::rtps::GUID_t, std::string> writers_;
};

/// Samples and serialized bytes one topic carried (every sample once, as a reader receives it).
struct TopicCount {
  std::atomic<std::uint64_t> samples{0}, bytes{0};
};

/// What the passive participant has learned, under one mutex.
struct Observed {
  std::mutex m;
  // The sim's clock: the first sample and the newest (wall time of arrival, sim seconds).
  bool clock_seen = false;
  Clock::time_point first_clock_wall, last_clock_wall;
  double first_clock_sim = 0, last_clock_sim = 0, tick_s = 0.1, speed = 1.0;
  double sim_reported_rtf = 0;  ///< SimClock_.real_time_factor of the newest sample (the sim's own figure)
  std::uint64_t clock_samples = 0;
  std::vector<std::pair<double, double>> clock_trace;  ///< (wall s since start, sim s), while measuring
  bool tracing = false;
  Clock::time_point start = Clock::now();
  // Per robot: the sim's command deadline misses so far, and whether a command has arrived.
  std::map<std::string, std::uint32_t> deadline_misses;
  std::set<std::string> commanded;
  // Labelled victims of the registry (the recogniser's `match_distance_m` applies to them).
  std::map<std::uint32_t, std::pair<double, double>> labelled;
  fleet::AlertLatency latency;
  std::uint64_t alerts_raised = 0;

  /// One robot's actuator state (per robot or from a batch); under `m`.
  void on_sim_state(const msg::SimRobotState_& s) {
    auto& d = deadline_misses[s.robot_id()];
    d = std::max(d, s.deadline_misses());
    if (s.last_command_tick() > 0) commanded.insert(s.robot_id());
  }

  /// Sim seconds now: the newest clock sample plus the wall time since it, at most one tick on.
  double sim_now_locked() const {
    const double ahead = std::min(tick_s, seconds_since(last_clock_wall) * speed);
    return last_clock_sim + std::max(0.0, ahead);
  }
};

struct WsCount {
  std::atomic<std::uint64_t> fleet_msgs{0}, map_msgs{0}, bytes{0};
  std::atomic<bool> subscribed{false};
};

/// One Foxglove WebSocket client subscribed to the fleet and the merged map; counts what arrives.
void run_ws_client(int port, std::atomic<bool>& done, WsCount& count) {
  try {
    net::io_context ioc;
    websocket::stream<tcp::socket> ws(ioc);
    tcp::resolver resolver(ioc);
    for (;;) {
      try {
        net::connect(ws.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port)));
        break;
      } catch (const std::exception&) {
        if (done.load()) return;
        std::this_thread::sleep_for(std::chrono::milliseconds(200));  // the bridge is starting
      }
    }
    namespace fc = usar::bridge::foxglove_client;
    fc::handshake(ws, port);
    // Subscription 1: the fleet, 2: the merged map.
    if (!fc::subscribe_topics(ws, {usar::dds::topic::kFleet, usar::dds::topic::kMergedMap}, [&] { return done.load(); }))
      return;
    beast::flat_buffer buf;
    count.subscribed = true;
    while (!done.load()) {
      ws.read(buf);
      const std::size_t n = buf.size();
      std::uint32_t sub = 0;
      if (!ws.got_text() && n >= 5 && static_cast<const char*>(buf.data().data())[0] == 0x01) {
        std::memcpy(&sub, static_cast<const char*>(buf.data().data()) + 1, 4);
        count.bytes += n;
        if (sub == 1) ++count.fleet_msgs;
        if (sub == 2) ++count.map_msgs;
      }
      buf.consume(n);
    }
  } catch (const std::exception& e) {
    if (!done.load()) std::fprintf(stderr, "fleet: WebSocket client: %s\n", e.what());
  }
}

/// One process of the run, followed across restarts by its name.
struct ProcTrack {
  std::string name;
  pid_t pid = 0;
  std::uint64_t hwm = 0, rss = 0;
  double cpu0 = 0, cpu1 = 0;  ///< CPU seconds at the start and the end of the measurement
  std::map<std::string, std::uint64_t> threads0, threads1;  ///< thread name -> CPU ticks
  int restarts = 0;
};

std::string process_name(pid_t pid, const std::string& comm) {
  const auto args = bench::cmdline_of(pid);
  std::string prog = args.empty() ? comm : std::filesystem::path(args[0]).filename().string();
  for (std::size_t i = 0; i + 1 < args.size(); ++i)
    if (args[i] == "--robots") {
      const std::string& list = args[i + 1];
      const auto comma = list.find(',');
      const auto last = list.rfind(',');
      prog += " " + (comma == std::string::npos ? list : list.substr(0, comma) + ".." + list.substr(last + 1));
    }
  return prog;
}

/// CPU ticks per thread, named "name" for the main thread and "name/TID" for the others
/// (Fast DDS's threads keep the process's name).
std::map<std::string, std::uint64_t> thread_ticks(pid_t pid) {
  std::map<std::string, std::uint64_t> out;
  for (const auto& t : bench::threads_of(pid))
    out[t.tid == pid ? t.name + " (main)" : t.name + "/" + std::to_string(t.tid)] = t.cpu_ticks;
  return out;
}

std::string mib(std::uint64_t b) {
  char s[32];
  std::snprintf(s, sizeof s, "%.0f", static_cast<double>(b) / 1048576.0);
  return s;
}

}  // namespace

int main(int argc, char** argv) {
  int robots = 3, seconds = 20, per_process = 0, startup_timeout = 180;
  bench::ServiceFlags flags;  // --domain, --set (for the whole system)
  double warmup = 5;
  bool no_wire = false;
  std::string keep, robot_states, candidates;
  usar::cli::ArgParser parser(
      "usage: fleet [--robots N] [--seconds S] [--warmup S] [--per-process K] [--domain D] [--no-wire]\n"
      "             [--startup-timeout S] [--keep DIR] [--robot-states per_robot|batch|both]\n"
      "             [--candidates per_robot|batch|both] [--set key=value ...]",
      "The whole system in real time at fleet scale (usar_launch, default profile): per process CPU and RSS,\n"
      "the sim's real-time factor, missed command deadlines, alert latency, bytes per robot per second.");
  parser.option("--robots", "N", "robots (the arena grows with sqrt(N))", robots)
      .option("--seconds", "S", "seconds measured, after the warm-up", seconds)
      .option("--warmup", "S", "seconds between every robot's first command and the measurement", warmup)
      .option("--per-process", "K", "robots per controller process (default: N spread over min(N, 4) processes)",
              per_process)
      .option("--startup-timeout", "S",
              "warm up and measure after this long even if not every robot is commanded yet (the result says how many)",
              startup_timeout)
      .flag("--no-wire", "no passive DDS reader of every topic (no byte counts: the readers' own cost is not added)",
            no_wire)
      .option("--keep", "DIR", "run in DIR and keep it (the launcher's log, journals); default: a temporary folder",
              keep)
      .option("--robot-states", "MODE",
              "sim.publish.robot_states: the sim's actuator states per robot, in one batch per tick, or both "
              "(default: the profile's)",
              robot_states)
      .option("--candidates", "MODE",
              "controller.publish.candidates: the controllers' victim candidates per robot, in one batch per "
              "process and tick, or both (default: the profile's)",
              candidates);
  bench::add_service_flags(parser, flags, 83, "a profile override for the system (usar_launch --set)");
  if (const auto exit_code = bench::parse_or_exit(parser, argc, argv, [&] {
        if (robots < 1 || seconds < 1 || warmup < 0 || per_process < 0)
          throw usar::cli::UsageError("--robots and --seconds must be >= 1, --warmup and --per-process >= 0");
      }))
    return *exit_code;
  const int domain = flags.resolved_domain(83);
  const bool tty = isatty(STDOUT_FILENO) != 0;

  const fleet::FleetPlan plan = fleet::plan_fleet(robots, per_process);
  const std::uint64_t available = bench::mem_available();
  if (const std::string why = fleet::memory_refusal(plan, available); !why.empty()) {
    std::fprintf(stderr, "fleet: refused: %s\n", why.c_str());
    return 2;
  }

  try {
    const std::string profile_path = std::filesystem::absolute(usar::resolve_profile_path("default")).string();
    const int port = 20000 + 2 * domain;
    std::vector<std::string> sets = fleet::plan_overrides(plan);
    for (const std::string& s : {std::string("hmi.http.enabled=false"), "hmi.foxglove.port=" + std::to_string(port),
                                 std::string("launch.status_period_s=0"), std::string("hmi.status_print_period_s=0")})
      sets.push_back(s);
    if (!robot_states.empty()) sets.push_back("sim.publish.robot_states=" + robot_states);
    if (!candidates.empty()) sets.push_back("controller.publish.candidates=" + candidates);
    sets.insert(sets.end(), flags.sets.begin(), flags.sets.end());
    std::vector<std::string> bench_sets = sets;
    bench_sets.push_back("dds.domain=" + std::to_string(domain));
    const usar::Profile profile = usar::load_profile(profile_path, bench_sets);  // validated before anything starts

    const std::filesystem::path dir = keep.empty() ? bench::fresh_run_dir("usar-fleet") : std::filesystem::path(keep);
    std::filesystem::create_directories(dir);
    const std::string log_path = (dir / "launch.log").string();

    std::printf("fleet: %d robots in a %d m x %d m arena (%d real, %d negative victims), %d controller process%s of %d,"
                " domain %d; expected RSS %s MiB of %s MiB available\n",
                plan.robots, plan.arena_m, plan.arena_m, plan.real_victims, plan.negative_victims,
                plan.controller_processes, plan.controller_processes == 1 ? "" : "es", plan.robots_per_process, domain,
                mib(plan.expected_rss_bytes).c_str(), mib(available).c_str());
    std::printf("fleet: launcher log %s\n", log_path.c_str());
    std::fflush(stdout);

    // The passive participant first, so it sees the clock from its first sample.
    Observed obs;
    double max_range = -1, match_distance = 0.5;
    for (const auto& r : profile.intervention.recognisers)
      if (r.type == "victim_spotted" && r.enabled) {
        max_range = r.params.get_or("max_range_m", 8.0);
        obs.latency.set_hold_off(r.hold_off_s);
        match_distance = r.params.get_or("match_distance_m", 0.5);
      }
    usar::dds::Participant participant(profile.dds, profile.qos, profile.time_scale(), "usar_fleet_bench");
    EndpointCount endpoints(profile.dds, domain);
    endpoints.ignore(participant.native()->guid().guidPrefix);
    std::map<std::string, std::unique_ptr<TopicCount>> counts;
    std::vector<std::unique_ptr<usar::recorder::Tap>> taps;
    std::vector<std::string> topics;
    for (const std::string& t : usar::recorder::all_topics(profile)) {
      const bool needed = t == usar::dds::topic::kClock || t == usar::dds::topic::kSimRobotState ||
                          t == usar::dds::topic::kSimRobotStates ||
                          t == usar::dds::topic::kVictimCandidates ||
                          t == usar::dds::topic::kVictimCandidatesBatch || t == usar::dds::topic::kAlerts ||
                          t == usar::dds::topic::kVictimRegistry;
      if (no_wire && !needed) continue;
      if (t.rfind("rt/usar/truth/", 0) == 0) continue;  // nobody else reads ground truth in a run: not on the wire
      if (!profile.ros2.enabled && t.rfind("rt/usar/", 0) != 0) continue;  // the ROS 2 streams are off
      topics.push_back(t);
    }
    for (const std::string& t : topics) {
      auto& c = counts[t];
      c = std::make_unique<TopicCount>();
      TopicCount* cp = c.get();
      taps.push_back(usar::recorder::make_tap(participant, t, [&obs, cp, max_range, match_distance](
                                                                    const usar::recorder::Received& r) {
        if (r.cdr == nullptr) return;
        ++cp->samples;
        cp->bytes += r.cdr->size();
        if (r.topic == usar::dds::topic::kClock) {
          msg::SimClock_ clock;
          if (!decode<msg::SimClock_PubSubType>(*r.cdr, clock)) return;
          std::lock_guard<std::mutex> l(obs.m);
          const auto now = Clock::now();
          const double sim = usar::dds::from_msg(clock.stamp()).seconds();
          if (!obs.clock_seen) {
            obs.clock_seen = true;
            obs.first_clock_wall = now;
            obs.first_clock_sim = sim;
          }
          obs.last_clock_wall = now;
          obs.last_clock_sim = sim;
          ++obs.clock_samples;
          if (clock.tick_period() > 0) obs.tick_s = clock.tick_period();
          if (clock.speed() > 0) obs.speed = clock.speed();
          obs.sim_reported_rtf = clock.real_time_factor();
          if (obs.tracing) obs.clock_trace.emplace_back(std::chrono::duration<double>(now - obs.start).count(), sim);
        } else if (r.topic == usar::dds::topic::kSimRobotState) {
          msg::SimRobotState_ s;
          if (!decode<msg::SimRobotState_PubSubType>(*r.cdr, s)) return;
          std::lock_guard<std::mutex> l(obs.m);
          obs.on_sim_state(s);
        } else if (r.topic == usar::dds::topic::kSimRobotStates) {
          msg::SimRobotStates_ b;
          if (!decode<msg::SimRobotStates_PubSubType>(*r.cdr, b)) return;
          std::lock_guard<std::mutex> l(obs.m);
          for (const auto& s : b.states()) obs.on_sim_state(s);
        } else if (r.topic == usar::dds::topic::kVictimRegistry) {
          msg::VictimRecord_ v;
          if (!decode<msg::VictimRecord_PubSubType>(*r.cdr, v)) return;
          std::lock_guard<std::mutex> l(obs.m);
          if (v.label() == msg::LABEL_UNKNOWN)
            obs.labelled.erase(v.victim_id());
          else
            obs.labelled[v.victim_id()] = {v.position().x(), v.position().y()};
        } else if ((r.topic == usar::dds::topic::kVictimCandidates ||
                    r.topic == usar::dds::topic::kVictimCandidatesBatch) && max_range >= 0) {
          // victim_spotted's condition: an object within max_range_m that no label covers.
          const auto spotted = [&](const msg::VictimCandidates_& v) {
            bool holds = false;
            for (const auto& cand : v.candidates()) {
              if (!std::isfinite(cand.range()) || cand.range() > max_range) continue;
              bool covered = false;
              for (const auto& [id, p] : obs.labelled)
                covered = covered || std::hypot(p.first - cand.position().x(), p.second - cand.position().y()) <= match_distance;
              holds = holds || !covered;
            }
            obs.latency.on_condition(v.robot_id(), v.tick(), static_cast<double>(v.tick()) * obs.tick_s, holds);
          };
          if (r.topic == usar::dds::topic::kVictimCandidatesBatch) {
            msg::VictimCandidatesBatch_ b;
            if (!decode<msg::VictimCandidatesBatch_PubSubType>(*r.cdr, b)) return;
            std::lock_guard<std::mutex> l(obs.m);
            usar::dds::for_each_robot(b, spotted);
          } else {
            msg::VictimCandidates_ v;
            if (!decode<msg::VictimCandidates_PubSubType>(*r.cdr, v)) return;
            std::lock_guard<std::mutex> l(obs.m);
            spotted(v);
          }
        } else if (r.topic == usar::dds::topic::kAlerts) {
          msg::Alert_ a;
          if (!decode<msg::Alert_PubSubType>(*r.cdr, a)) return;
          if (a.kind() != "victim_spotted") return;
          std::lock_guard<std::mutex> l(obs.m);
          if (a.state() == msg::ALERT_RESOLVED)
            obs.latency.on_alert_resolved(a.robot_id(), usar::dds::from_msg(a.resolved_at()).seconds());
          if (a.state() != msg::ALERT_RAISED) return;
          ++obs.alerts_raised;
          obs.latency.on_alert_raised(a.alert_id(), a.robot_id(), usar::dds::from_msg(a.raised_at()).seconds(),
                                      obs.sim_now_locked());
        }
      }));
    }

    // The system.
    std::vector<std::string> launch_args{profile_path, "--domain", std::to_string(domain), "--new-mission", "--quiet"};
    for (const auto& s : sets) launch_args.insert(launch_args.end(), {"--set", s});
    usar::process::ChildProcess launcher =
        bench::start_service({"usar_launch", launch_args, dir, log_path, std::chrono::milliseconds(30000)});
    const auto t_start = Clock::now();

    std::atomic<bool> ws_done{false};
    WsCount ws;
    std::thread ws_thread(run_ws_client, port, std::ref(ws_done), std::ref(ws));
    // Whatever ends this scope: the system is asked to stop (its bridge closes the client's
    // connection) and the client's thread joined.
    struct StopOnExit {
      std::atomic<bool>& done;
      usar::process::ChildProcess& system;
      std::thread& client;
      ~StopOnExit() {
        done = true;
        system.request_stop();
        if (client.joinable()) client.join();
      }
    } stop_on_exit{ws_done, launcher, ws_thread};

    // Phases: starting (until every robot's commands reach the sim), warm-up, measuring.
    enum class Phase { kStarting, kWarmup, kMeasuring } phase = Phase::kStarting;
    Clock::time_point t_up{}, t_measure{}, t_end{};
    std::map<std::string, ProcTrack> procs;
    std::map<std::string, std::uint32_t> misses_at_measure;
    std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> counts_at_measure, counts_at_end;
    std::map<std::string, fleet::StreamEndpoints> ends_at_end;
    const double wall_tick_s = profile.sim.clock.tick_s / profile.sim.clock.speed;
    std::uint64_t ws_at_measure[3] = {0, 0, 0};
    double sim_at_measure = 0, startup_s = 0;
    usar::progress::Printer progress(stdout, tty, 10.0);  // in place on a terminal, every 10 s otherwise
    std::uint32_t startup_misses = 0;
    double bench_cpu0 = 0, bench_cpu1 = 0;
    const long hz = sysconf(_SC_CLK_TCK);
    auto sample_processes = [&](bool at_start, bool at_end) {
      for (pid_t pid : bench::children_of(launcher.pid())) {
        const auto st = bench::parse_stat(bench::read_text("/proc/" + std::to_string(pid) + "/stat"));
        if (!st) continue;
        const std::string name = process_name(pid, st->comm);
        ProcTrack& p = procs[name];
        if (p.pid != 0 && p.pid != pid) ++p.restarts;
        p.name = name;
        p.pid = pid;
        const auto mem = bench::parse_status_memory(bench::read_text("/proc/" + std::to_string(pid) + "/status"));
        p.hwm = std::max(p.hwm, mem.hwm);
        p.rss = mem.rss;
        const double cpu = static_cast<double>(st->cpu_ticks) / static_cast<double>(hz);
        if (at_start) {
          p.cpu0 = cpu;
          p.threads0 = thread_ticks(pid);
        }
        if (at_end) {
          p.cpu1 = cpu;
          p.threads1 = thread_ticks(pid);
        }
      }
    };
    const auto snapshot_counts = [&] {
      std::map<std::string, std::pair<std::uint64_t, std::uint64_t>> out;
      for (const auto& [t, c] : counts) out[t] = {c->samples.load(), c->bytes.load()};
      return out;
    };

    bool failed = false;
    std::string failure;
    for (;;) {
      if (!launcher.running()) {
        failed = true;
        failure = "the launcher ended (" + launcher.exit_status()->describe() + "); see " + log_path;
        break;
      }
      std::this_thread::sleep_for(std::chrono::milliseconds(250));
      const double elapsed = seconds_since(t_start);
      std::size_t up = 0;
      double rtf_now = 0;
      {
        std::lock_guard<std::mutex> l(obs.m);
        up = obs.commanded.size();
        if (obs.clock_seen && obs.last_clock_wall > obs.first_clock_wall)
          rtf_now = (obs.last_clock_sim - obs.first_clock_sim) /
                    std::chrono::duration<double>(obs.last_clock_wall - obs.first_clock_wall).count();
      }
      if (phase == Phase::kStarting && up >= static_cast<std::size_t>(plan.robots)) {
        phase = Phase::kWarmup;
        t_up = Clock::now();
        startup_s = elapsed;
      }
      if (phase == Phase::kStarting && elapsed > startup_timeout) {
        // A fleet that never gets every robot going is a result too: measure what there is.
        std::printf("%sfleet: only %zu of %d robots commanded after %d s: measuring anyway\n", tty ? "\n" : "", up,
                    plan.robots, startup_timeout);
        phase = Phase::kWarmup;
        t_up = Clock::now();
        startup_s = elapsed;
      }
      if (phase == Phase::kWarmup && seconds_since(t_up) >= warmup) {
        sample_processes(true, false);
        {
          std::lock_guard<std::mutex> l(obs.m);
          misses_at_measure = obs.deadline_misses;
          for (const auto& [r, m] : misses_at_measure) startup_misses += m;
          obs.latency.reset_counts();
          obs.tracing = true;
          obs.clock_trace.clear();
          sim_at_measure = obs.last_clock_sim;
        }
        counts_at_measure = snapshot_counts();
        ws_at_measure[0] = ws.fleet_msgs;
        ws_at_measure[1] = ws.map_msgs;
        ws_at_measure[2] = ws.bytes;
        bench_cpu0 = bench::cpu_seconds(getpid());
        t_measure = Clock::now();
        phase = Phase::kMeasuring;
      }
      if (phase == Phase::kMeasuring && seconds_since(t_measure) >= seconds) {
        sample_processes(false, true);
        counts_at_end = snapshot_counts();
        ends_at_end = endpoints.snapshot();
        bench_cpu1 = bench::cpu_seconds(getpid());
        t_end = Clock::now();
        break;
      }
      if (phase != Phase::kMeasuring || static_cast<int>(elapsed * 4) % 4 == 0) sample_processes(false, false);

      // Progress: one line in place on a terminal, a plain line every 10 s otherwise.
      char line[256];
      const double eta_total = phase == Phase::kMeasuring ? seconds - seconds_since(t_measure)
                               : phase == Phase::kWarmup  ? warmup - seconds_since(t_up) + seconds
                                                          : -1;
      std::uint64_t total_rss = 0;
      for (const auto& [name, p] : procs) total_rss += p.rss;
      std::snprintf(line, sizeof line, "fleet: %s  %-10s robots commanded %zu/%d  sim %.2fx  RSS %s MiB  %s",
                    usar::progress::clock_text(elapsed).c_str(),
                    phase == Phase::kStarting ? "starting" : phase == Phase::kWarmup ? "warm-up" : "measuring", up,
                    plan.robots, rtf_now, mib(total_rss).c_str(),
                    eta_total >= 0 ? usar::progress::eta_text(eta_total).c_str() : "ETA: after start-up");
      progress.show(line, elapsed);
    }
    progress.finish();

    // The results, before the system stops (stopping changes nothing measured).
    const double wall = std::chrono::duration<double>(t_end - t_measure).count();
    double rtf = 0, rtf_min10 = 0;
    std::uint32_t missed = 0;
    std::size_t commanded = 0;
    double sim_rtf = 0;
    std::uint64_t clock_samples = 0;
    std::vector<double> lat, stamped, lags;
    int unmatched = 0, unanswered = 0, runs = 0, held = 0;
    std::uint64_t alerts = 0;
    if (!failed) {
      std::lock_guard<std::mutex> l(obs.m);
      const auto& tr = obs.clock_trace;
      if (tr.size() >= 2) rtf = (tr.back().second - tr.front().second) / (tr.back().first - tr.front().first);
      // The slowest 10 s window of sim progress (the whole window if shorter).
      rtf_min10 = rtf;
      for (std::size_t i = 0, j = 0; i < tr.size(); ++i) {
        while (j < tr.size() && tr[j].first - tr[i].first < 10.0) ++j;
        if (j == tr.size()) break;
        rtf_min10 = std::min(rtf_min10, (tr[j].second - tr[i].second) / (tr[j].first - tr[i].first));
      }
      for (const auto& [r, m] : obs.deadline_misses) {
        const auto it = misses_at_measure.find(r);
        missed += m - (it == misses_at_measure.end() ? 0 : it->second);
      }
      lat = obs.latency.latencies_s();
      stamped = obs.latency.stamped_latencies_s();
      unmatched = obs.latency.alerts_without_condition();
      unanswered = obs.latency.runs_without_alert();
      runs = obs.latency.runs();
      held = obs.latency.held_runs();
      lags = obs.latency.lags_s();
      alerts = obs.alerts_raised;
      commanded = obs.commanded.size();
      sim_rtf = obs.sim_reported_rtf;
      clock_samples = obs.clock_trace.size();
      (void)sim_at_measure;
    }

    ws_done = true;
    launcher.request_stop();
    const auto stopped = launcher.wait_or_kill(Clock::now() + std::chrono::seconds(60));
    if (ws_thread.joinable()) ws_thread.join();
    taps.clear();
    if (failed) {
      std::fprintf(stderr, "fleet: failed: %s\n", failure.c_str());
      return 1;
    }

    nlohmann::json j;
    j["robots"] = plan.robots;
    j["arena_m"] = plan.arena_m;
    j["controller_processes"] = plan.controller_processes;
    j["robots_per_process"] = plan.robots_per_process;
    j["startup_s"] = startup_s;
    j["warmup_s"] = warmup;
    j["measured_s"] = wall;
    j["real_time_factor"] = rtf;
    j["real_time_factor_min_10s"] = rtf_min10;
    j["real_time_factor_sim_reported"] = sim_rtf;
    j["clock_samples"] = clock_samples;
    j["robots_commanded"] = commanded;
    j["missed_deadlines"] = missed;
    j["missed_deadlines_before"] = startup_misses;
    j["alerts_raised"] = alerts;
    bench::ResultTable alert_table("victim_spotted alerts, sim time", "s");
    alert_table.add("latency", "latency: condition on the wire -> alert received", bench::summarize(lat))
        .add("stamped", "the same to the alert's raised_at", bench::summarize(stamped))
        .add("lag", "lag: raised_at -> received (every alert)", bench::summarize(lags));
    const bench::Summary& al = alert_table.row("latency");
    const bench::Summary& lag = alert_table.row("lag");
    j["alert_latency"] = {{"timed", al.n},
                          {"p50_s", al.p50},
                          {"p99_s", al.p99},
                          {"max_s", al.max},
                          {"stamped_p99_s", alert_table.row("stamped").p99},
                          {"lag_p50_s", lag.p50},
                          {"lag_p99_s", lag.p99},
                          {"lag_max_s", lag.max},
                          {"held", held},
                          {"conditions", runs},
                          {"conditions_without_alert", unanswered},
                          {"alerts_without_condition", unmatched}};
    std::uint64_t total_bytes = 0, total_samples = 0;
    nlohmann::json jt = nlohmann::json::array();
    std::vector<std::pair<std::uint64_t, std::string>> by_bytes;
    for (const auto& [t, c] : counts_at_end) {
      const auto b0 = counts_at_measure[t];
      const std::uint64_t s = c.first - b0.first, b = c.second - b0.second;
      total_bytes += b;
      total_samples += s;
      by_bytes.emplace_back(b, t);
      if (s == 0) continue;
      const fleet::StreamEndpoints e = ends_at_end[t];
      const fleet::StreamFigures f = fleet::stream_figures(s, b, wall, wall_tick_s, e);
      jt.push_back({{"topic", t},
                    {"samples", s},
                    {"bytes_per_s", static_cast<double>(b) / wall},
                    {"samples_per_s", f.samples_per_s},
                    {"bytes_per_sample", f.bytes_per_sample},
                    {"writers", e.writers},
                    {"readers", e.readers},
                    {"filtered_readers", e.filtered_readers},
                    {"deliveries_per_tick", f.deliveries_per_tick},
                    {"delivered_bytes_per_s", f.delivered_bytes_per_s}});
    }
    std::sort(by_bytes.rbegin(), by_bytes.rend());
    j["wire"] = no_wire ? nlohmann::json(nullptr)
                        : nlohmann::json{{"bytes_per_robot_per_s", static_cast<double>(total_bytes) / wall / plan.robots},
                                         {"samples_per_s", static_cast<double>(total_samples) / wall},
                                         {"topics", jt}};
    j["websocket"] = {{"subscribed", ws.subscribed.load()},
                      {"fleet_msgs", ws.fleet_msgs - ws_at_measure[0]},
                      {"merged_map_msgs", ws.map_msgs - ws_at_measure[1]},
                      {"bytes_per_s", static_cast<double>(ws.bytes - ws_at_measure[2]) / wall}};
    std::uint64_t rss_end = 0, rss_peak = 0;
    double cpu_total = 0;
    // Sim seconds the window covered: the passive reader's clock figure, else the sim's own (a
    // starved run may deliver no clock sample to the bench). CPU seconds per sim second are what
    // the machine's load changes least (the load slows the sim, and the work per tick stays).
    const double sim_s = (rtf > 0 ? rtf : sim_rtf) * wall;
    const auto per_sim_s = [&](double cpu_s) { return sim_s > 0 ? cpu_s / sim_s : 0.0; };
    nlohmann::json jp = nlohmann::json::array();
    for (const auto& [name, p] : procs) {
      const double cpu = 100.0 * (p.cpu1 - p.cpu0) / wall;
      rss_end += p.rss;
      rss_peak += p.hwm;
      cpu_total += cpu;
      std::vector<std::pair<double, std::string>> threads;
      for (const auto& [tn, t1] : p.threads1) {
        const auto it = p.threads0.find(tn);
        const std::uint64_t t0 = it == p.threads0.end() ? 0 : it->second;
        threads.emplace_back(static_cast<double>(t1 - t0) / static_cast<double>(hz), tn);  // CPU s
      }
      std::sort(threads.rbegin(), threads.rend());
      nlohmann::json jth = nlohmann::json::array(), jall = nlohmann::json::array();
      for (std::size_t i = 0; i < threads.size(); ++i) {
        const nlohmann::json t = {{"thread", threads[i].second},
                                  {"cpu_percent", 100.0 * threads[i].first / wall},
                                  {"cpu_s_per_sim_s", per_sim_s(threads[i].first)}};
        if (i < 3) jth.push_back(t);
        if (threads[i].first > 0) jall.push_back(t);
      }
      jp.push_back({{"name", name},
                    {"cpu_percent", cpu},
                    {"cpu_s_per_sim_s", per_sim_s(p.cpu1 - p.cpu0)},
                    {"rss_peak_bytes", p.hwm},
                    {"rss_end_bytes", p.rss},
                    {"restarts", p.restarts},
                    {"top_threads", jth},
                    {"threads", jall}});
    }
    j["processes"] = jp;
    j["sim_seconds_measured"] = sim_s;
    j["cpu_s_per_sim_s_total"] = per_sim_s(cpu_total * wall / 100.0);
    j["cpu_percent_total"] = cpu_total;
    j["rss_end_bytes_total"] = rss_end;
    j["rss_peak_bytes_total"] = rss_peak;
    j["bench_cpu_percent"] = 100.0 * (bench_cpu1 - bench_cpu0) / wall;
    j["stopped_cleanly"] = stopped.status.clean() && !stopped.killed;

    // The table.
    std::printf("fleet: %d robots, %d controller processes, start-up %.0f s, warm-up %.0f s, measured %.1f s\n",
                plan.robots, plan.controller_processes, startup_s, warmup, wall);
    std::printf("  %-34s %7s %9s %10s %10s  %s\n", "process", "CPU %", "CPU-s/sim-s", "peak MiB", "end MiB",
                "busiest threads (CPU %)");
    for (const auto& p : jp) {
      std::string th;
      for (const auto& t : p["top_threads"]) {
        char s[96];
        std::snprintf(s, sizeof s, "%s%s %.0f", th.empty() ? "" : ", ", t["thread"].get<std::string>().c_str(),
                      t["cpu_percent"].get<double>());
        th += s;
      }
      std::printf("  %-34s %7.1f %9.3f %10s %10s  %s\n", p["name"].get<std::string>().c_str(),
                  p["cpu_percent"].get<double>(), p["cpu_s_per_sim_s"].get<double>(), mib(p["rss_peak_bytes"]).c_str(),
                  mib(p["rss_end_bytes"]).c_str(), th.c_str());
    }
    std::printf("  %-34s %7.1f %9.3f %10s %10s  (over %.1f sim s)\n", "total", cpu_total,
                j["cpu_s_per_sim_s_total"].get<double>(), mib(rss_peak).c_str(), mib(rss_end).c_str(), sim_s);
    std::printf("  %-34s %7.1f  (this bench: the passive reader and the WebSocket client, not in the total)\n", "fleet bench",
                j["bench_cpu_percent"].get<double>());
    std::printf("  robots commanded: %zu of %d\n", commanded, plan.robots);
    std::printf("  sim real-time factor: %.3f (slowest 10 s: %.3f; the sim's own figure %.3f; %llu clock samples received)\n",
                rtf, rtf_min10, sim_rtf, static_cast<unsigned long long>(clock_samples));
    std::printf("  command deadlines missed: %u while measuring (%u before it)\n", missed, startup_misses);
    alert_table.print();
    std::printf("  victim_spotted conditions: %d, %d without an alert, %d held off, %d alerts without a seen condition\n",
                runs, unanswered, held, unmatched);
    if (!no_wire) {
      std::printf("  DDS payload (serialized samples, each counted once): %.0f bytes per robot per second; largest:",
                  static_cast<double>(total_bytes) / wall / plan.robots);
      for (std::size_t i = 0; i < std::min<std::size_t>(4, by_bytes.size()); ++i)
        std::printf(" %s %.0f B/robot/s", by_bytes[i].second.c_str(),
                    static_cast<double>(by_bytes[i].first) / wall / plan.robots);
      std::printf("\n");
    }
    if (!no_wire) {
      std::printf("  per stream (samples the passive reader received; writers and readers from discovery, this bench's"
                  " left out; deliveries = samples x the readers each reaches, a key filter's readers counted once):\n");
      std::printf("  %-34s %9s %9s %7s %8s %12s %12s\n", "topic", "samples/s", "B/sample", "writers", "readers",
                  "deliv./tick", "deliv. kB/s");
      for (const auto& t : j["wire"]["topics"]) {
        char readers[32];
        std::snprintf(readers, sizeof readers, "%d%s", t["readers"].get<int>(),
                      t["filtered_readers"].get<int>() > 0
                          ? ("+" + std::to_string(t["filtered_readers"].get<int>()) + "f").c_str()
                          : "");
        std::printf("  %-34s %9.1f %9.0f %7d %8s %12.1f %12.1f\n", t["topic"].get<std::string>().c_str(),
                    t["samples_per_s"].get<double>(), t["bytes_per_sample"].get<double>(), t["writers"].get<int>(),
                    readers, t["deliveries_per_tick"].get<double>(), t["delivered_bytes_per_s"].get<double>() / 1000.0);
      }
    }
    std::printf("  WebSocket client: %llu fleet, %llu merged-map messages, %.0f bytes/s\n",
                static_cast<unsigned long long>(j["websocket"]["fleet_msgs"].get<std::uint64_t>()),
                static_cast<unsigned long long>(j["websocket"]["merged_map_msgs"].get<std::uint64_t>()),
                j["websocket"]["bytes_per_s"].get<double>());
    bench::print_result_line("fleet", j);
    if (keep.empty()) {
      std::error_code ec;
      std::filesystem::remove_all(dir, ec);
    }
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "fleet: %s\n", e.what());
    return 1;
  }
}
