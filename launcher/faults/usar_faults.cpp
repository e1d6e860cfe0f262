// usar_faults: fault injection (issue 21, item 5; docs/reliability.md).
//
//   usar_faults [--lockstep] [--kills N | --minutes M] [--seed S] [--domain D] [--kill-sim]
//               [--wait MIN MAX] [--set key=value]...
//
// Runs the default (or lockstep) profile under usar_launch and kills (SIGKILL) a service chosen
// at random (seeded; the seed is printed) at random moments, N times or for M minutes, while a
// scripted operator sends every robot waypoints and labels the victims in the registry through
// the bridge's operator API. After each restart it checks and prints:
//   - the other robots never stopped (no command-lapse safe stop);
//   - a killed controller's robots safe-stopped within the command timeout (0.3 s of sim time,
//     published with the next tick) and resumed;
//   - every command got exactly one reply (at the end: none lost, none twice);
//   - the registry's revisions and the alerts' ids have no gap and none was reused;
//   - what a console sees over the Foxglove WebSocket (victim registry, fleet state) equals what
//     the bridge publishes on DDS.
// With --kill-sim the sim is among the services killed: its death ends the mission (the
// launcher exits 3, "the mission is over"), so the run starts the launcher again with --resume
// and checks that the mission's data came back (the same revisions, ids and labels) and that
// the numbering continues without a gap. The checks are launcher/faults/core/fault_checks.h.
// Exit code 0 when every check passed, 1 when one failed, 2 for a bad command line.
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <usar_idl/alertsPubSubTypes.h>
#include <usar_idl/fleetPubSubTypes.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <boost/asio.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <chrono>
#include <cstdio>
#include <cstring>
#include <deque>
#include <fstream>
#include <functional>
#include <limits>
#include <map>
#include <memory>
#include <mutex>
#include <nlohmann/json.hpp>
#include <optional>
#include <sstream>
#include <thread>

#include "common/core/args.h"
#include "common/dds/cdr.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/process/child_process.h"
#include "bench/support/run.h"
#include "bench/support/stats.h"
#include "hmi_bridge/tools/foxglove_ws_client.h"
#include "launcher/faults/core/fault_checks.h"
#include "system/profile/profile.h"
#include "tests/support/proc_table.h"
#include "tests/support/scripted_operator.h"

namespace {

namespace msg = usar_msgs::msg::dds_;
namespace beast = boost::beast;
namespace websocket = beast::websocket;
namespace net = boost::asio;
using tcp = net::ip::tcp;
using Clock = std::chrono::steady_clock;
using namespace std::chrono_literals;
using usar::dds::from_cdr;
using usar::dds::to_cdr;
namespace faults = usar::faults;
using Reply = usar::testing::ScriptedOperator::Reply;

double since(Clock::time_point t) { return std::chrono::duration<double>(Clock::now() - t).count(); }

using usar::testing::wait_until;

/// How long any one awaited event may take before the run calls it a failure (a loaded 2-core
/// machine; in lockstep a dead controller costs the sim's 2-s barrier timeout per tick).
constexpr auto kDeadline = 60s;

struct Options {
  bool lockstep = false;
  int kills = 0;
  double minutes = 0.0;
  int seed = 2112;
  int domain = 0;
  bool kill_sim = false;
  double min_wait_s = 1.0, max_wait_s = 4.0;
  std::vector<std::string> sets;
};

/// The newest 64 samples of a stream, by key (fleet states by tick), in arrival order: a resumed
/// mission starts its ticks at 0 again.
class RecentSamples {
 public:
  void put(const std::string& k, std::string v) {
    if (items_.count(k) == 0) order_.push_back(k);
    items_[k] = std::move(v);
    while (order_.size() > 64) {
      items_.erase(order_.front());
      order_.pop_front();
    }
  }
  const std::map<std::string, std::string>& items() const { return items_; }
  void clear() {
    items_.clear();
    order_.clear();
  }

 private:
  std::map<std::string, std::string> items_;
  std::deque<std::string> order_;
};

/// The operator of this run (its command ids and its replies' operator_id).
constexpr const char* kOperator = "faults";

/// What the run observes over DDS, as the checks need it, at one moment.
struct Observation {
  std::size_t sim_total = 0;                  ///< actuator-state samples received so far
  std::vector<faults::SimSample> sim;         ///< those from the index asked for on
  std::map<std::uint32_t, msg::VictimRecord_> victims;
  std::map<std::string, std::string> registry;  ///< victim id -> CDR, the bridge's view
  std::map<std::string, std::string> fleet;     ///< tick -> CDR, the newest 64
  std::vector<std::string> sequence_problems;   ///< registry revisions and alert ids
  std::uint64_t newest_revision = 0, newest_alert = 0;
};

/// What the run observes over DDS. Callbacks run on Fast DDS threads; snapshot() reads it all
/// under one lock.
class Observer {
 public:
  explicit Observer(usar::dds::Participant& p) {
    using usar::dds::Participant;
    auto deep = [&](std::string_view topic, bool durable) {
      usar::QosRole role = p.roles().get(Participant::info(topic).role);
      role.history_depth = std::max(role.history_depth, 64);
      if (durable) role.durability = usar::Durability::kTransientLocal;
      return role;
    };
    {
      usar::dds::Reader<msg::SimRobotState_PubSubType>::Options o;
      o.role = deep(usar::dds::topic::kSimRobotState, false);
      o.on_sample = [this](const msg::SimRobotState_& s, const auto&) {
        std::lock_guard<std::mutex> l(m_);
        sim_.push_back({s.robot_id(), usar::dds::from_msg(s.stamp()).seconds(),
                        usar::dds::from_msg(s.last_command_stamp()).seconds(), s.safe_stopped(),
                        s.stop_reason().rfind("safe stop", 0) == 0});
      };
      sim_reader_ = std::make_unique<usar::dds::Reader<msg::SimRobotState_PubSubType>>(p, usar::dds::topic::kSimRobotState, o);
    }
    {
      usar::dds::Reader<msg::VictimRecord_PubSubType>::Options o;
      o.role = deep(usar::dds::topic::kVictimRegistry, true);
      o.on_sample = [this](const msg::VictimRecord_& v, const auto&) {
        std::lock_guard<std::mutex> l(m_);
        if (v.revision() > 0) revisions_.seen(v.revision(), identity(v));
        registry_[std::to_string(v.victim_id())] = to_cdr<msg::VictimRecord_PubSubType>(v);
        victims_[v.victim_id()] = v;
      };
      registry_reader_ = std::make_unique<usar::dds::Reader<msg::VictimRecord_PubSubType>>(p, usar::dds::topic::kVictimRegistry, o);
    }
    {
      usar::dds::Reader<msg::Alert_PubSubType>::Options o;
      o.role = deep(usar::dds::topic::kAlerts, true);
      o.on_sample = [this](const msg::Alert_& a, const auto&) {
        std::lock_guard<std::mutex> l(m_);
        alerts_.seen(a.alert_id(), a.robot_id() + " " + a.recogniser() + " @" + std::to_string(a.raised_tick()),
                     static_cast<int>(a.state()));
      };
      alert_reader_ = std::make_unique<usar::dds::Reader<msg::Alert_PubSubType>>(p, usar::dds::topic::kAlerts, o);
    }
    {
      usar::dds::Reader<msg::FleetState_PubSubType>::Options o;
      o.on_sample = [this](const msg::FleetState_& f, const auto&) {
        std::lock_guard<std::mutex> l(m_);
        fleet_.put(std::to_string(f.tick()), to_cdr<msg::FleetState_PubSubType>(f));
      };
      fleet_reader_ = std::make_unique<usar::dds::Reader<msg::FleetState_PubSubType>>(p, usar::dds::topic::kFleet, o);
    }
  }

  static std::string identity(const msg::VictimRecord_& v) {
    return "victim " + std::to_string(v.victim_id()) + " label " + std::to_string(static_cast<int>(v.label())) + " by '" +
           v.labelled_by() + "'";
  }

  /// Everything observed so far, consistent (one lock); the actuator-state samples from index
  /// `sim_from` on (none by default: they are many).
  Observation snapshot(std::size_t sim_from = std::numeric_limits<std::size_t>::max()) const {
    std::lock_guard<std::mutex> l(m_);
    Observation o;
    o.sim_total = sim_.size();
    o.sim.assign(sim_.begin() + static_cast<std::ptrdiff_t>(std::min(sim_from, sim_.size())), sim_.end());
    o.victims = victims_;
    o.registry = registry_;
    o.fleet = fleet_.items();
    o.sequence_problems = revisions_.problems();
    const auto a = alerts_.problems();
    o.sequence_problems.insert(o.sequence_problems.end(), a.begin(), a.end());
    o.newest_revision = revisions_.newest();
    o.newest_alert = alerts_.newest();
    return o;
  }

 private:
  mutable std::mutex m_;
  std::vector<faults::SimSample> sim_;
  faults::SequenceLedger revisions_{"registry revision"};
  faults::SequenceLedger alerts_{"alert id"};
  std::map<std::string, std::string> registry_;  ///< victim id -> CDR, the bridge's view
  std::map<std::uint32_t, msg::VictimRecord_> victims_;
  RecentSamples fleet_;                          ///< tick -> CDR
  std::unique_ptr<usar::dds::Reader<msg::SimRobotState_PubSubType>> sim_reader_;
  std::unique_ptr<usar::dds::Reader<msg::VictimRecord_PubSubType>> registry_reader_;
  std::unique_ptr<usar::dds::Reader<msg::Alert_PubSubType>> alert_reader_;
  std::unique_ptr<usar::dds::Reader<msg::FleetState_PubSubType>> fleet_reader_;
};

/// A console as a browser is one: a Foxglove WebSocket client of the bridge, subscribed to the
/// victim registry and the fleet state, reconnecting whenever the bridge goes away (its view
/// starts empty again and is what the bridge sends a new client).
class ConsoleClient {
 public:
  explicit ConsoleClient(int port) : port_(port), thread_([this] { run(); }) {}
  ~ConsoleClient() {
    done_ = true;
    {
      std::lock_guard<std::mutex> l(m_);
      if (socket_) {
        beast::error_code ec;
        socket_->shutdown(tcp::socket::shutdown_both, ec);
      }
    }
    thread_.join();
  }
  std::map<std::string, std::string> registry_view() const {
    std::lock_guard<std::mutex> l(m_);
    return registry_;
  }
  std::map<std::string, std::string> fleet_view() const {
    std::lock_guard<std::mutex> l(m_);
    return fleet_.items();
  }
  int connections() const { return connections_.load(); }

 private:
  void run() {
    while (!done_) {
      try {
        session();
      } catch (const std::exception&) {
      }
      {
        std::lock_guard<std::mutex> l(m_);
        socket_ = nullptr;
        registry_.clear();
        fleet_.clear();
      }
      if (!done_) std::this_thread::sleep_for(100ms);
    }
  }
  void session() {
    net::io_context ioc;
    websocket::stream<tcp::socket> ws(ioc);
    tcp::resolver resolver(ioc);
    net::connect(ws.next_layer(), resolver.resolve("127.0.0.1", std::to_string(port_)));
    {
      std::lock_guard<std::mutex> l(m_);
      socket_ = &ws.next_layer();
    }
    namespace fc = usar::bridge::foxglove_client;
    fc::handshake(ws, port_);
    // Subscription 1: the victim registry, 2: the fleet.
    if (!fc::subscribe_topics(ws, {usar::dds::topic::kVictimRegistry, usar::dds::topic::kFleet}, [&] { return done_.load(); }))
      return;
    beast::flat_buffer buf;
    ++connections_;
    while (!done_) {
      ws.read(buf);
      const auto data = beast::buffers_to_string(buf.data());
      buf.consume(buf.size());
      const auto m = fc::message_data(ws.got_text(), data);
      if (!m) continue;
      std::lock_guard<std::mutex> l(m_);
      if (m->subscription == 1) {
        msg::VictimRecord_ v;
        if (from_cdr<msg::VictimRecord_PubSubType>(m->payload, v))
          registry_[std::to_string(v.victim_id())] = to_cdr<msg::VictimRecord_PubSubType>(v);
      } else if (m->subscription == 2) {
        msg::FleetState_ f;
        if (from_cdr<msg::FleetState_PubSubType>(m->payload, f)) fleet_.put(std::to_string(f.tick()), to_cdr<msg::FleetState_PubSubType>(f));
      }
    }
  }

  int port_;
  std::atomic<bool> done_{false};
  std::atomic<int> connections_{0};
  mutable std::mutex m_;
  tcp::socket* socket_ = nullptr;
  std::map<std::string, std::string> registry_;
  RecentSamples fleet_;
  std::thread thread_;
};

/// usar_launch running the profile, its output in a file this run reads.
class Launch {
 public:
  Launch(const std::string& bin, const std::string& dir, const std::vector<std::string>& args, int n)
      : log_(dir + "/launch-" + std::to_string(n) + ".log") {
    usar::process::ChildOptions o;
    o.argv = {bin + "/usar_launch"};
    o.argv.insert(o.argv.end(), args.begin(), args.end());
    o.working_dir = dir;
    o.output = usar::process::OutputMode::kFile;
    o.output_file = log_;
    o.stop_grace = 30s;
    child_ = std::make_unique<usar::process::ChildProcess>(std::move(o));
  }
  std::string output() const {
    std::ifstream f(log_);
    return std::string((std::istreambuf_iterator<char>(f)), std::istreambuf_iterator<char>());
  }
  bool says(const std::string& what) const { return output().find(what) != std::string::npos; }
  usar::process::ChildProcess& child() { return *child_; }
  const std::string& log() const { return log_; }

 private:
  std::string log_;
  std::unique_ptr<usar::process::ChildProcess> child_;
};

class FaultRun {
 public:
  FaultRun(Options o, std::string bin) : o_(std::move(o)), bin_(std::move(bin)) {
    char tmpl[] = "/tmp/usar_faults.XXXXXX";
    if (!mkdtemp(tmpl)) throw std::runtime_error("cannot create a folder in /tmp for the run's state");
    dir_ = tmpl;
    const int ws_port = 20000 + 2 * o_.domain;
    overrides_ = {"dds.domain=" + std::to_string(o_.domain), "hmi.foxglove.port=" + std::to_string(ws_port),
                  "hmi.http.port=" + std::to_string(ws_port + 1), "controller.state_dir=" + dir_ + "/controllers",
                  // A restart 1 s after the death: the sim's command timeout surely passes first, so
                  // the robots' safe stop is an event to wait for; the budget never runs out here.
                  "launch.restart.initial_backoff_s=1", "launch.restart.max_restarts=1000",
                  "launch.status_period_s=0.5"};
    overrides_.insert(overrides_.end(), o_.sets.begin(), o_.sets.end());
    profile_ = usar::load_profile(profile_name(), overrides_);
    robots_ = profile_.robot_ids();
    ws_port_ = ws_port;
  }

  int run() {
    std::printf("[faults] %s, %zu robots, seed %d, %s; domain %d; state and logs in %s\n", profile_name().c_str(),
                robots_.size(), o_.seed,
                o_.kills > 0 ? (std::to_string(o_.kills) + " kills").c_str()
                             : (std::to_string(o_.minutes) + " min").c_str(),
                o_.domain, dir_.c_str());
    std::fflush(stdout);
    participant_ = std::make_unique<usar::dds::Participant>(profile_.dds, profile_.qos, profile_.time_scale(), "usar_faults");
    observer_ = std::make_unique<Observer>(*participant_);
    usar::testing::ScriptedOperatorOptions oo;
    oo.resend = oo.deadline = kDeadline;  // one id per command: each must be answered exactly once
    oo.refused_pause = 200ms;
    oo.durable_replies = true;
    oo.id_prefix = "f" + std::to_string(o_.seed) + "-";
    operator_ = std::make_unique<usar::testing::ScriptedOperator>(*participant_, kOperator, oo);
    console_ = std::make_unique<ConsoleClient>(ws_port_);
    start_launch(false);
    if (!await_fleet(0, 0)) return finish(false);
    std::vector<std::string> services = robots_;
    services.push_back("intervention");
    services.push_back("hmi");
    if (o_.kill_sim) services.push_back("sim");
    faults::KillPlan plan(static_cast<std::uint64_t>(o_.seed), services, o_.min_wait_s, o_.max_wait_s);
    began_ = Clock::now();
    const double budget_s = o_.minutes * 60.0;
    int round = 0;
    bool ok = true;
    while (ok && (o_.kills > 0 ? round < o_.kills : since(began_) < budget_s)) {
      ok = operate(round) && kill_and_check(round, plan.next());
      ++round;
      std::printf("[faults] %s\n", faults::progress_line(round, o_.kills, since(began_), budget_s).c_str());
      std::fflush(stdout);
    }
    kills_ = round;
    return finish(ok && operate(round));
  }

 private:
  std::string profile_name() const { return o_.lockstep ? "lockstep" : "default"; }

  void start_launch(bool resume) {
    std::vector<std::string> a{profile_name(), "--verbose"};
    a.push_back(resume ? "--resume" : "--new-mission");
    for (const auto& s : overrides_) a.insert(a.end(), {"--set", s});
    launch_ = std::make_unique<Launch>(bin_, dir_, a, ++launches_);
  }

  bool fail(const std::string& why) {
    problems_.push_back(why);
    std::printf("[faults] FAILED: %s (launcher log: %s)\n", why.c_str(), launch_->log().c_str());
    std::fflush(stdout);
    return false;
  }

  // Every robot runs (a sample not stopped since sample `from`) and a bridge matched the
  // operator's writers after `matches` matches: the fleet is up.
  bool await_fleet(std::size_t from, int matches) {
    if (!wait_until([&] {
          std::set<std::string> moving;
          for (const auto& x : observer_->snapshot(from).sim)
            if (!x.safe_stopped) moving.insert(x.robot);
          return moving.size() == robots_.size() && operator_->bridge_matches() > matches && operator_->matched();
        }, kDeadline))
      return fail("the fleet did not come up");
    return true;
  }

  // One command through the operator API (`send`, one of the scripted operator's), answered
  // once: a bridge that has not heard from the robot yet (just restarted) refuses it, and with
  // `retry_refused` the operator asks again under a new id.
  bool command(const std::function<std::optional<Reply>()>& send, const std::string& what, bool retry_refused) {
    std::optional<Reply> last;
    const auto r = retry_refused ? operator_->until_accepted(send, &last) : (last = send());
    if (r) return true;  // accepted, or (not retried) a verdict, which is all that is asked
    if (!last) return fail(what + ": no reply to " + operator_->sent().back());
    return fail(what + ": refused until the deadline: " + last->reason());
  }

  // The scripted operator: a waypoint per robot and a label for every victim it has not labelled.
  bool operate(int round) {
    for (std::size_t i = 0; i < robots_.size(); ++i) {
      const double x = 3.0 + 4.0 * static_cast<double>(i % 4), y = 2.0 + 2.0 * (round % 8);
      if (!command([&] { return operator_->waypoint(robots_[i], x, y); }, "waypoint for " + robots_[i], true)) return false;
    }
    const auto victims = observer_->snapshot().victims;
    for (const auto& [id, v] : victims) {
      if (v.labelled_by() == kOperator) continue;
      const auto label = id % 2 == 0 ? msg::LABEL_NEGATIVE : msg::LABEL_REAL;
      if (!command([&, id = id] { return operator_->label(id, label); }, "label of victim " + std::to_string(id), false))
        return false;
      ++labels_;
    }
    return true;
  }

  // Every command the operator sent and every reply to it: each must be answered exactly once.
  faults::ReplyLedger reply_ledger() const {
    faults::ReplyLedger ledger;
    for (const auto& id : operator_->sent()) ledger.sent(id);
    for (const auto& r : operator_->replies())
      if (r.operator_id() == kOperator) ledger.replied(r.command_id(), r.status() == msg::REPLY_ACCEPTED);
    return ledger;
  }

  std::vector<pid_t> pids_of(const std::string& service) const {
    // Whole arguments (a trailing space): domain 9 is not 90-99, robot_1 is not robot_10.
    using usar::testing::find_processes;
    const std::string dom = "dds.domain=" + std::to_string(o_.domain) + " ";
    if (service == "sim") return find_processes({"usar_sim ", dom});
    if (service == "hmi") return find_processes({"usar_bridge ", dom});
    if (service == "intervention") return find_processes({"usar_intervention ", dom});
    return find_processes({"usar_controller ", "--robots " + service + " ", dom});
  }

  static std::string role_of(const std::string& service) {
    if (service == "hmi") return "bridge";
    if (service == "intervention" || service == "sim") return service;
    return "controller";
  }

  bool kill_and_check(int round, const std::pair<std::string, double>& next) {
    const auto& [victim, wait_s] = next;
    // A random moment: the fleet runs on for `wait_s` before the kill.
    std::this_thread::sleep_for(std::chrono::duration<double>(wait_s));
    const auto pids = pids_of(victim);
    if (pids.size() != 1) return fail("kill " + std::to_string(round + 1) + ": " + std::to_string(pids.size()) +
                                      " processes for " + victim + " (one expected)");
    const std::size_t from = observer_->snapshot().sim_total;
    const int matches = operator_->bridge_matches();
    const auto killed_at = Clock::now();
    kill(pids[0], SIGKILL);
    ++restarts_[victim];
    if (victim == "sim") return sim_killed(round, killed_at);
    const int n = restarts_[victim];
    const std::string running = victim + ": " + role_of(victim) + " running (restarted " + std::to_string(n) +
                                (n == 1 ? " time" : " times");
    if (!wait_until([&] { return launch_->says(running); }, kDeadline)) return fail("no '" + running + "'");
    const double back_s = since(killed_at);
    recovery_[role_of(victim)].push_back(back_s);
    char line[512];
    std::string detail;
    std::set<std::string> excused;
    if (role_of(victim) == "controller") {
      excused.insert(victim);
      faults::SafeStop stop;
      if (!wait_until([&] {
            stop = faults::check_safe_stop(observer_->snapshot(from).sim, victim, profile_.sim.command_timeout_s,
                                           profile_.sim.clock.tick_s, o_.lockstep);
            return stop.problem.empty() || (stop.after_s && stop.problem.find("did not resume") == std::string::npos);
          }, kDeadline))
        return fail(stop.problem);
      if (!stop.problem.empty()) return fail(stop.problem);
      if (stop.required)
        std::snprintf(line, sizeof line, "; %s safe-stopped %.2f s of sim time after its last command and resumed",
                      victim.c_str(), *stop.after_s);
      else  // lockstep: the sim waited for the controller
        std::snprintf(line, sizeof line,
                      "; %s's commands came back after %.2f s of sim time without them (no safe stop due)",
                      victim.c_str(), stop.longest_lapse_s);
      detail = line;
    }
    if (victim == "hmi" && !wait_until([&] { return operator_->bridge_matches() > matches; }, kDeadline))
      return fail("the operator's writers never matched the restarted bridge");
    // The fleet works: the operator's next commands are answered, nobody else stopped.
    if (!operate(round + 100)) return false;
    const auto stopped = faults::lapse_stopped(observer_->snapshot(from).sim, excused);
    if (!stopped.empty()) {
      std::string who;
      for (const auto& r : stopped) who += " " + r;
      return fail("robots stopped while " + victim + " was down:" + who);
    }
    if (!sequences_and_views()) return false;
    const Observation seen = observer_->snapshot();
    std::snprintf(line, sizeof line, "[faults] kill %d: %s (%s) back in %.2f s%s; others never stopped; %zu commands, "
                  "each answered; registry revisions 1..%llu and alert ids 1..%llu without gaps; console = bridge\n",
                  round + 1, victim.c_str(), role_of(victim).c_str(), back_s, detail.c_str(), operator_->sent().size(),
                  static_cast<unsigned long long>(seen.newest_revision),
                  static_cast<unsigned long long>(seen.newest_alert));
    std::fputs(line, stdout);
    std::fflush(stdout);
    return true;
  }

  // The sim's death ends the mission: the launcher says so and stops; the mission is resumed
  // with --resume and its data must come back whole.
  bool sim_killed(int round, Clock::time_point killed_at) {
    const auto st = launch_->child().wait(kDeadline);
    if (!st || st->shell_code() != 3 || !launch_->says("the mission is over"))
      return fail("the sim's death did not end the mission (exit 3, 'the mission is over')");
    const Observation seen = observer_->snapshot();
    const auto& before = seen.victims;
    const std::uint64_t revision = seen.newest_revision;
    const std::size_t from = seen.sim_total;
    const int matches = operator_->bridge_matches();
    restarts_.clear();  // a new launcher counts its restarts afresh
    start_launch(true);
    if (!await_fleet(from, matches)) return false;
    const double back_s = since(killed_at);
    recovery_["sim (mission resumed)"].push_back(back_s);
    // Every record the operator saw before is back as it was (or newer).
    if (!wait_until([&] {
          const auto now = observer_->snapshot().victims;
          for (const auto& [id, v] : before) {
            auto it = now.find(id);
            if (it == now.end() || it->second.revision() < v.revision()) return false;
          }
          return true;
        }, kDeadline))
      return fail("the resumed mission lost registry records");
    if (!operate(round + 100) || !sequences_and_views()) return false;
    std::printf("[faults] kill %d: sim: the mission ended (exit 3) and was resumed in %.2f s; %zu victims back, "
                "registry revisions continue above %llu without gaps; console = bridge\n",
                round + 1, back_s, before.size(), static_cast<unsigned long long>(revision));
    std::fflush(stdout);
    return true;
  }

  // Sequence numbers without gaps; the console's view equals the bridge's.
  bool sequences_and_views() {
    const auto seq = observer_->snapshot().sequence_problems;
    if (!seq.empty()) return fail(seq.front() + (seq.size() > 1 ? " (and " + std::to_string(seq.size() - 1) + " more)" : ""));
    std::vector<std::string> diff;
    if (!wait_until([&] {
          const Observation bridge = observer_->snapshot();
          diff = faults::view_differences("victim", console_->registry_view(), bridge.registry, false);
          const auto f = faults::view_differences("fleet tick", console_->fleet_view(), bridge.fleet, true);
          diff.insert(diff.end(), f.begin(), f.end());
          return diff.empty();
        }, kDeadline))
      return fail(diff.front());
    return true;
  }

  int finish(bool ok) {
    // Every reply that will come has come: the ledger is complete.
    wait_until([&] { return reply_ledger().problems().empty(); }, 10s);
    const faults::ReplyLedger ledger = reply_ledger();
    const Observation seen = observer_->snapshot();
    for (const auto& p : ledger.problems()) problems_.push_back(p);
    for (const auto& p : seen.sequence_problems) problems_.push_back(p);
    if (launch_) {
      launch_->child().request_stop();
      const auto r = launch_->child().wait_or_kill(Clock::now() + 30s);
      if (ok && !launch_->says("all services stopped cleanly")) problems_.push_back("the launcher did not stop cleanly");
      (void)r;
    }
    std::printf("[faults] %s: %d kills in %.1f min, seed %d; %zu commands sent, %zu accepted, each answered once; "
                "%zu labels; registry revisions 1..%llu, alert ids 1..%llu; console reconnections %d\n",
                ok && problems_.empty() ? "passed" : "FAILED", kills_, since(began_) / 60.0, o_.seed,
                ledger.sent_count(), ledger.accepted_count(), labels_,
                static_cast<unsigned long long>(seen.newest_revision),
                static_cast<unsigned long long>(seen.newest_alert), console_ ? console_->connections() : 0);
    for (const auto& [role, v] : recovery_)
      std::printf("[faults] recovery of %s (kill -> running again, wall): p50 %.2f s, max %.2f s (n=%zu)\n", role.c_str(),
                  usar::bench::percentile(v, 0.5), usar::bench::percentile(v, 1.0), v.size());
    std::printf("[faults] samples lost: %zu (replies missing or doubled, registry revisions and alert ids missing or reused)\n",
                problems_.size());
    for (const auto& p : problems_) std::printf("[faults] problem: %s\n", p.c_str());
    std::fflush(stdout);
    return ok && problems_.empty() ? 0 : 1;
  }

  Options o_;
  std::string bin_, dir_;
  std::vector<std::string> overrides_;
  usar::Profile profile_;
  std::vector<std::string> robots_;
  int ws_port_ = 0;
  std::unique_ptr<usar::dds::Participant> participant_;  ///< declared first: destroyed after its readers and writers
  std::unique_ptr<Observer> observer_;
  std::unique_ptr<usar::testing::ScriptedOperator> operator_;
  std::unique_ptr<ConsoleClient> console_;
  std::unique_ptr<Launch> launch_;
  int launches_ = 0, kills_ = 0;
  std::size_t labels_ = 0;
  std::map<std::string, int> restarts_;
  std::map<std::string, std::vector<double>> recovery_;
  std::vector<std::string> problems_;
  Clock::time_point began_ = Clock::now();
};

}  // namespace

int main(int argc, char** argv) {
  Options o;
  usar::cli::ArgParser parser(
      "usage: usar_faults [--lockstep] [--kills N | --minutes M] [--seed S] [--domain D] [--kill-sim]\n"
      "                   [--min-wait S] [--max-wait S] [--set key=value]...",
      "Fault injection: kill -9 of random services of a supervised run under a scripted operator, with checks after "
      "each restart (docs/reliability.md).");
  parser.flag("--lockstep", "the lockstep profile instead of the default (real time)", o.lockstep)
      .option("--kills", "N", "kill this many times (default: 20 unless --minutes)", o.kills)
      .option("--minutes", "M", "kill until M minutes have passed", o.minutes)
      .option("--seed", "S", "the seed of which service dies and when (default 2112)", o.seed)
      .option("--domain", "D", "DDS domain (not 0; default: $USAR_DOMAIN, else 42)", o.domain)
      .flag("--kill-sim", "the sim may be killed too: the mission ends and is resumed (--resume)", o.kill_sim)
      .option("--min-wait", "S", "shortest wait before a kill (s, default 1)", o.min_wait_s)
      .option("--max-wait", "S", "longest wait before a kill (s, default 4)", o.max_wait_s)
      .repeated("--set", "key=value", "a profile override for every service", o.sets);
  try {
    if (!parser.parse(argc, argv)) return 0;
    if (o.domain == 0) o.domain = usar::bench::domain_from_env(42);
    if (o.domain <= 0 || o.domain > 232) throw usar::cli::UsageError("--domain: " + std::to_string(o.domain) +
                                                                     " (allowed: 1 .. 232; never 0, it kills processes on that domain)");
    if (o.kills < 0 || o.minutes < 0) throw usar::cli::UsageError("--kills and --minutes must not be negative");
    if (o.kills == 0 && o.minutes == 0) o.kills = 20;
    if (o.min_wait_s < 0 || o.max_wait_s < o.min_wait_s)
      throw usar::cli::UsageError("--min-wait and --max-wait: 0 <= min <= max");
  } catch (const usar::cli::UsageError& e) {
    std::fprintf(stderr, "%s\n", e.what());
    return 2;
  }
  char self[4096];
  const ssize_t n = readlink("/proc/self/exe", self, sizeof self - 1);
  self[n > 0 ? n : 0] = '\0';
  const std::string exe(self);
  const std::string bin = exe.substr(0, exe.rfind('/'));
  try {
    FaultRun run(o, bin);
    return run.run();
  } catch (const std::exception& e) {
    std::fprintf(stderr, "usar_faults: %s\n", e.what());
    return 1;
  }
}
