// usar_soak (`./usar soak [--robots 50] [--minutes 30]`): the whole system in real time under
// usar_launch with a scripted operator (waypoints, gain edits, victim labels at a steady rate);
// every --sample seconds the RSS of every process (/proc), the deadline counters and the
// journals' sizes; at the end a table and PASS/FAIL (RSS growth after the warm-up, deadline
// misses, journals bounded). docs/reliability.md, "Soak".
#include <signal.h>
#include <sys/stat.h>
#include <unistd.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/fleetPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <optional>
#include <mutex>
#include <random>
#include <sstream>
#include <thread>

#include "bench/support/proc.h"
#include "bench/support/run.h"
#include "common/core/args.h"
#include "common/core/progress.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/dds/topics.h"
#include "common/process/child_process.h"
#include "system/node/node_main.h"
#include "system/profile/profile.h"
#include "tests/soak/soak_report.h"
#include "tests/support/proc_table.h"
#include "tests/support/process.h"
#include "tests/support/scripted_operator.h"

namespace usar {
namespace {

namespace msg = usar_msgs::msg::dds_;
using Clock = std::chrono::steady_clock;
/// The exit code of a run stopped by SIGINT / SIGTERM (128 + SIGINT, as a shell reports Ctrl-C).
constexpr int kInterrupted = 130;
/// intervention.resolved_history in a soak (the profile's 200 would fill after about an hour).
constexpr int kResolvedAlertsKept = 5;

struct Options {
  int robots = 50;
  double minutes = 30;
  double sample_s = 10;
  double warmup_minutes = 2;
  double period_s = 1.0;
  int journal_kib = 256;
  int domain = -1;
  std::string profile = "default";
  std::string out;
  std::string report;  ///< only summarise this samples file
  std::vector<std::string> sets;
};


// What the fleet reports over DDS: the deadline counters per robot, the sim's real-time factor.
class FleetWatch {
 public:
  explicit FleetWatch(dds::Participant& p) {
    dds::Reader<msg::RobotStatus_PubSubType>::Options so;
    so.on_sample = [this](const msg::RobotStatus_& s, const auto&) {
      std::lock_guard<std::mutex> l(mutex_);
      Robot& r = robots_[s.robot_id()];
      r.online = true;
      // A stale-sensor stop (the controller's sensor deadline or its sim-time timeout) counts once per episode.
      const bool stale = s.stop_reason().rfind("sensor data stale", 0) == 0;
      if (stale && !r.stale) ++r.stale_stops;
      r.stale = stale;
      r.map_kib = s.map_kib();
    };
    status_ = std::make_unique<dds::Reader<msg::RobotStatus_PubSubType>>(p, dds::topic::kStatus, so);
    dds::Reader<msg::SimRobotState_PubSubType>::Options to;
    to.on_sample = [this](const msg::SimRobotState_& s, const auto&) {
      std::lock_guard<std::mutex> l(mutex_);
      Robot& r = robots_[s.robot_id()];
      r.command_misses = std::max<std::uint64_t>(r.command_misses, s.deadline_misses());
    };
    sim_ = std::make_unique<dds::Reader<msg::SimRobotState_PubSubType>>(p, dds::topic::kSimRobotState, to);
    dds::Reader<msg::SimClock_PubSubType>::Options co;
    co.on_sample = [this](const msg::SimClock_& c, const auto&) {
      std::lock_guard<std::mutex> l(mutex_);
      rtf_ = c.real_time_factor();
      sim_s_ = dds::from_msg(c.stamp()).seconds();
      if (measuring_) min_rtf_ = std::min(min_rtf_, rtf_);
    };
    clock_ = std::make_unique<dds::Reader<msg::SimClock_PubSubType>>(p, dds::topic::kClock, co);
    dds::Reader<msg::FleetState_PubSubType>::Options fo;
    fo.on_sample = [this](const msg::FleetState_& f, const auto&) {
      std::lock_guard<std::mutex> l(mutex_);
      bridge_map_kib_ = f.map_kib();
    };
    fleet_ = std::make_unique<dds::Reader<msg::FleetState_PubSubType>>(p, dds::topic::kFleet, fo);
  }
  std::size_t online(const std::vector<std::string>& ids) const {
    std::lock_guard<std::mutex> l(mutex_);
    std::size_t n = 0;
    for (const auto& id : ids) n += robots_.count(id) && robots_.at(id).online ? 1 : 0;
    return n;
  }
  /// Deadlines the robot missed so far: the sim's command-deadline counter and stale-sensor stops.
  std::uint64_t misses(const std::string& id) const {
    std::lock_guard<std::mutex> l(mutex_);
    auto it = robots_.find(id);
    return it == robots_.end() ? 0 : it->second.command_misses + it->second.stale_stops;
  }
  /// Over every robot, the whole run: {command deadlines missed (the sim's counter), stale-sensor stops}.
  /// What the robots' maps hold (KiB, from their statuses), or nothing if none of them reported.
  std::optional<std::uint64_t> map_kib(const std::vector<std::string>& ids) const {
    std::lock_guard<std::mutex> l(mutex_);
    std::optional<std::uint64_t> sum;
    for (const auto& id : ids)
      if (auto it = robots_.find(id); it != robots_.end() && it->second.online) sum = sum.value_or(0) + it->second.map_kib;
    return sum;
  }
  /// What the bridge's maps hold (KiB, FleetState_.map_kib), or nothing before its first fleet state.
  std::optional<std::uint64_t> bridge_map_kib() const {
    std::lock_guard<std::mutex> l(mutex_);
    return bridge_map_kib_;
  }
  std::pair<std::uint64_t, std::uint64_t> totals() const {
    std::lock_guard<std::mutex> l(mutex_);
    std::pair<std::uint64_t, std::uint64_t> t{0, 0};
    for (const auto& [id, r] : robots_) {
      t.first += r.command_misses;
      t.second += r.stale_stops;
    }
    return t;
  }
  void start_measuring() {
    std::lock_guard<std::mutex> l(mutex_);
    measuring_ = true;
  }
  double rtf() const {
    std::lock_guard<std::mutex> l(mutex_);
    return rtf_;
  }
  double min_rtf() const {
    std::lock_guard<std::mutex> l(mutex_);
    return min_rtf_;
  }
  double sim_s() const {
    std::lock_guard<std::mutex> l(mutex_);
    return sim_s_;
  }

 private:
  struct Robot {
    bool online = false, stale = false;
    std::uint64_t stale_stops = 0, command_misses = 0, map_kib = 0;
  };
  mutable std::mutex mutex_;
  std::map<std::string, Robot> robots_;
  double rtf_ = 0, min_rtf_ = 1e9, sim_s_ = 0;
  bool measuring_ = false;
  std::optional<std::uint64_t> bridge_map_kib_;
  std::unique_ptr<dds::Reader<msg::RobotStatus_PubSubType>> status_;
  std::unique_ptr<dds::Reader<msg::SimRobotState_PubSubType>> sim_;
  std::unique_ptr<dds::Reader<msg::SimClock_PubSubType>> clock_;
  std::unique_ptr<dds::Reader<msg::FleetState_PubSubType>> fleet_;
};

// A journal's size and the compactions seen (its `<path>.1` renewed, or the file shrank).
class JournalWatch {
 public:
  JournalWatch(std::string name, std::string path) : name_(std::move(name)), path_(std::move(path)) {}
  void sample(double t, std::vector<soak::Sample>& out) {
    struct stat st {};
    const std::uint64_t bytes = ::stat(path_.c_str(), &st) == 0 ? static_cast<std::uint64_t>(st.st_size) : 0;
    struct stat bk {};
    std::string backup;
    if (::stat((path_ + ".1").c_str(), &bk) == 0)
      backup = std::to_string(bk.st_ino) + ":" + std::to_string(bk.st_mtim.tv_sec) + "." + std::to_string(bk.st_mtim.tv_nsec);
    if ((!backup.empty() && backup != backup_) || bytes < bytes_) ++compactions_;
    backup_ = backup;
    bytes_ = bytes;
    out.push_back({t, "journal_bytes", name_, 0, bytes});
    out.push_back({t, "journal_compactions", name_, 0, compactions_});
  }
  const std::string& name() const { return name_; }
  std::uint64_t bytes() const { return bytes_; }

 private:
  std::string name_, path_, backup_;
  std::uint64_t bytes_ = 0, compactions_ = 0;
};

// The launcher's service name for a child's command line ("usar_controller ... --robots robot_3 ..." -> robot_3).
std::string service_of(const std::string& cmdline, std::vector<std::string>& robots) {
  robots.clear();
  std::istringstream in(cmdline);
  std::string program, word, prev;
  in >> program;
  const std::string base = program.substr(program.find_last_of('/') + 1);
  while (in >> word) {
    if (prev == "--robots") {
      std::stringstream ids(word);
      std::string id;
      while (std::getline(ids, id, ',')) robots.push_back(id);
    }
    prev = word;
  }
  if (base == "usar_sim") return "sim";
  if (base == "usar_intervention") return "intervention";
  if (base == "usar_bridge") return "hmi";
  if (base == "usar_controller" && !robots.empty())
    return robots.size() == 1 ? robots[0] : robots.front() + ".." + robots.back();
  return base;
}

// The scripted operator at a steady rate: one action per period, in turn a waypoint (the
// robot's queue cleared first, so it stays one long), a gain edit, a victim label (a new one
// while unlabelled victims remain, else one relabelled).
void operate(testing::ScriptedOperator& op, const Options& o, const std::vector<std::string>& robots, double width,
             double height, const std::atomic<bool>& stop) {
  std::mt19937 rng(2121);
  std::uniform_real_distribution<double> x(1.0, width - 1.0), y(1.0, height - 1.0);
  auto next = Clock::now();
  for (std::uint64_t step = 0; !stop.load(); ++step) {
    const std::string& robot = robots[(step / 3) % robots.size()];
    switch (step % 3) {
      case 0:
        op.clear_waypoints(robot);
        op.waypoint(robot, x(rng), y(rng));
        break;
      case 1:
        op.set_param(robot, "explore", "avoid_static_obstacles", "gain", 1.0 + 0.25 * static_cast<double>(step % 5));
        break;
      default: {
        const auto reg = op.registry();
        if (reg.empty()) {
          op.waypoint(robot, x(rng), y(rng));
          break;
        }
        const msg::VictimRecord_* pick = nullptr;
        for (const auto& [id, r] : reg)
          if (r.label() == msg::LABEL_UNKNOWN) {
            pick = &r;
            break;
          }
        if (pick == nullptr) pick = &std::next(reg.begin(), static_cast<long>((step / 3) % reg.size()))->second;
        op.label(pick->victim_id(), pick->label() == msg::LABEL_REAL ? msg::LABEL_NEGATIVE : msg::LABEL_REAL);
      }
    }
    next += std::chrono::microseconds(static_cast<long>(o.period_s * 1e6));
    while (!stop.load() && Clock::now() < next) std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
}

soak::Limits limits_for(const Options& o, const std::vector<std::string>& journals) {
  soak::Limits limits;
  limits.warmup_s = o.warmup_minutes * 60.0;
  for (const auto& j : journals) limits.journal_threshold[j] = static_cast<std::uint64_t>(o.journal_kib) * 1024u;
  return limits;
}

// --report FILE: the verdict of a samples file written before (the same rules, no run).
int report_only(const Options& o) {
  std::ifstream in(o.report);
  if (!in) throw std::runtime_error("cannot read " + o.report);
  const auto samples = soak::read_samples(in, o.report);
  std::vector<std::string> journals;
  for (const auto& s : samples)
    if (s.kind == "journal_bytes" && std::find(journals.begin(), journals.end(), s.name) == journals.end())
      journals.push_back(s.name);
  const auto limits = limits_for(o, journals);
  const soak::Report r = soak::summarise(samples, limits);
  std::cout << soak::format(r, limits);
  return r.pass ? 0 : 1;
}

int run(const Options& o) {
  namespace fs = std::filesystem;
  // Ctrl-C / SIGTERM: stop sampling, stop the launcher (and so every service) and report what
  // was measured; the launcher's own process group does not get the terminal's SIGINT.
  node::install_signal_handlers();
  const std::string out = fs::absolute(o.out).string();
  fs::create_directories(out);
  setenv("USAR_DOMAIN", std::to_string(o.domain).c_str(), 1);
  // The bridge's command-id window is sized to fill in the first half of the warm-up, so that
  // what it holds is at its bound when RSS is compared: the profile's 20,000 ids would take 5.6 h
  // at one command a second to fill, and a window filling is growth that stops, not a leak
  // (docs/reliability.md, "Soak"). Likewise the alerts the intervention service keeps for late
  // joiners: each live alert instance holds a payload of Alert_'s maximum size in the alert
  // writer's pool (about 29 KB), and the profile's 200 resolved ones take about an hour of the
  // soak's alerts to fill; 5 fill in its first minutes. A --set of any of these keys wins.
  const int window = std::max(1, static_cast<int>(0.5 * o.warmup_minutes * 60.0 / o.period_s));
  std::vector<std::string> sets = {"hmi.command_ids=" + std::to_string(window),
                                   "hmi.verdicts_per_operator=" + std::to_string(window),
                                   "intervention.resolved_history=" + std::to_string(kResolvedAlertsKept)};
  sets.insert(sets.end(), o.sets.begin(), o.sets.end());
  sets.push_back("world.robots=" + std::to_string(o.robots));
  sets.push_back("hmi.journal_compact_kib=" + std::to_string(o.journal_kib));
  sets.push_back("intervention.journal_compact_kib=" + std::to_string(o.journal_kib));
  const auto ports = testing::port_overrides();
  for (std::size_t i = 1; i < ports.size(); i += 2) sets.push_back(ports[i]);
  const Profile profile = load_profile(o.profile, sets);
  const std::vector<std::string> robots = profile.robot_ids();

  process::ChildOptions lo;
  lo.argv = {testing::bin("usar_launch"), o.profile};
  for (const auto& s : sets) {
    lo.argv.push_back("--set");
    lo.argv.push_back(s);
  }
  lo.working_dir = out;
  lo.output = process::OutputMode::kFile;
  lo.output_file = out + "/launch.log";
  lo.stop_grace = std::chrono::seconds(60);
  std::printf("soak: %d robots, %.1f min, sample every %.0f s, warm-up %.1f min, an operator action every %.2f s, "
              "journals compacted past %d KiB, command-id window %d ids and %d resolved alerts kept (unless --set); domain %d; "
              "in %s; load average %s\n",
              o.robots, o.minutes, o.sample_s, o.warmup_minutes, o.period_s, o.journal_kib, window, kResolvedAlertsKept,
              o.domain, out.c_str(),
              bench::load_average().c_str());
  std::fflush(stdout);
  process::ChildProcess launch(lo);

  dds::Participant participant(profile.dds, profile.qos, profile.time_scale(), "usar_soak");
  FleetWatch fleet(participant);
  testing::ScriptedOperator op(participant, "soak");
  const auto up_by = Clock::now() + std::chrono::seconds(60 + 4 * o.robots);
  while (fleet.online(robots) < robots.size() || !op.matched()) {
    if (node::shutdown_requested()) {
      const auto stopped = launch.stop(std::chrono::seconds(60));
      std::fprintf(stderr, "soak: interrupted before the fleet was up (%zu of %zu robots online); launcher %s\n",
                   fleet.online(robots), robots.size(), stopped.status.describe().c_str());
      return kInterrupted;
    }
    if (!launch.running() || Clock::now() > up_by) {
      std::fprintf(stderr, "soak: the fleet did not come up: %zu of %zu robots online, operator API %s (%s)\n",
                   fleet.online(robots), robots.size(), op.matched() ? "matched" : "not matched",
                   launch.running() ? "timed out" : "the launcher exited");
      return 3;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(200));
  }
  const auto t0 = Clock::now();
  const double total_s = o.minutes * 60.0, warmup_s = o.warmup_minutes * 60.0;
  std::printf("soak: %zu robots online (launcher pid %ld); measuring\n", robots.size(), static_cast<long>(launch.pid()));
  std::fflush(stdout);

  std::atomic<bool> stop{false};
  std::thread operator_thread(
      [&] { operate(op, o, robots, profile.world.generator.width_m, profile.world.generator.height_m, stop); });
  std::ofstream csv(out + "/samples.csv");
  csv << soak::kCsvHeader;
  std::vector<JournalWatch> journals;
  if (!profile.intervention.journal_path.empty())
    journals.emplace_back("alerts", fs::path(out) / profile.intervention.journal_path);
  if (!profile.hmi.journal_path.empty()) journals.emplace_back("bridge", fs::path(out) / profile.hmi.journal_path);
  std::vector<soak::Sample> all;
  // On a terminal in place, otherwise a line a minute and the last.
  usar::progress::Printer progress(stdout, isatty(STDOUT_FILENO) != 0, 60.0);
  bool died = false, measuring = false, interrupted = false;
  double t_end = 0;
  for (double next = 0;; next += o.sample_s) {
    while (Clock::now() < t0 + std::chrono::duration<double>(next) && !node::shutdown_requested())
      std::this_thread::sleep_for(std::chrono::milliseconds(50));
    const double t = std::chrono::duration<double>(Clock::now() - t0).count();
    t_end = t;
    if (node::shutdown_requested()) {
      interrupted = true;
      break;
    }
    if (!measuring && t >= warmup_s) {
      fleet.start_measuring();
      measuring = true;
    }
    if (!launch.running()) {
      died = true;
      break;
    }
    std::vector<soak::Sample> s;
    std::uint64_t rss_total = 0, misses = 0;
    std::size_t processes = 0;
    std::vector<std::string> ids;
    for (const auto& e : testing::list_processes()) {
      if (e.pid != launch.pid() && e.ppid != launch.pid()) continue;
      const auto rss = testing::rss_kib(e.pid);
      if (!rss) continue;
      const std::string name = e.pid == launch.pid() ? "launch" : service_of(e.cmdline, ids);
      s.push_back({t, "rss_kib", name, e.pid, *rss});
      std::uint64_t m = 0;
      for (const auto& id : ids) m += fleet.misses(id);
      s.push_back({t, "deadline_misses", name, e.pid, m});
      const auto maps = name == "hmi" ? fleet.bridge_map_kib() : fleet.map_kib(ids);
      if (maps) s.push_back({t, "map_kib", name, e.pid, *maps});
      rss_total += *rss;
      misses += m;
      ++processes;
    }
    for (auto& j : journals) j.sample(t, s);
    for (const auto& x : s) csv << soak::to_csv(x);
    csv.flush();
    all.insert(all.end(), s.begin(), s.end());
    char line[512];
    std::string js;
    for (const auto& j : journals)
      js += (js.empty() ? "" : ", ") + j.name() + " " + std::to_string(j.bytes() / 1024) + "/" + std::to_string(o.journal_kib);
    std::snprintf(line, sizeof line,
                  "[soak] %s / %s, %s | %zu processes, %.0f MiB | sim t=%.0f s, x%.2f | misses %llu | journals %s KiB | "
                  "%zu commands, %zu accepted",
                  usar::progress::clock_text(t).c_str(), usar::progress::clock_text(total_s).c_str(),
                  usar::progress::eta_text(total_s - t).c_str(), processes,
                  static_cast<double>(rss_total) / 1024.0, fleet.sim_s(), fleet.rtf(),
                  static_cast<unsigned long long>(misses), js.c_str(), op.answered() + op.unanswered(),
                  op.accepted().size());
    progress.show(line, t, t >= total_s);
    if (t >= total_s) break;
  }
  progress.finish();
  if (interrupted) std::printf("soak: interrupted at %.0f s of %.0f; stopping the launcher and reporting what was sampled\n", t_end, total_s);
  std::fflush(stdout);
  stop.store(true);
  operator_thread.join();
  const auto unanswered_once = op.not_answered_once();
  const auto stopped = launch.stop(std::chrono::seconds(60));
  csv.close();

  std::vector<std::string> names;
  for (const auto& j : journals) names.push_back(j.name());
  const soak::Limits limits = limits_for(o, names);
  const soak::Report report = soak::summarise(all, limits);
  std::ostringstream r;
  r << "# Soak: " << o.robots << " robots, " << o.minutes << " min (real time)"
    << (interrupted ? ", interrupted at " + std::to_string(static_cast<int>(t_end)) + " s" : std::string()) << "\n\n"
    << soak::format(report, limits) << "\n"
    << "operator: " << op.answered() + op.unanswered() << " commands, " << op.accepted().size() << " accepted, "
    << op.refused() << " refused, " << op.unanswered() << " unanswered; accepted but not answered exactly once: "
    << unanswered_once.size() << "\n";
  for (const auto& [why, n] : op.refusals()) r << "  refused " << n << "x: " << why << "\n";
  const auto [command_misses, stale_stops] = fleet.totals();
  r << "deadline misses, whole run, every robot: " << command_misses << " velocity-command deadlines (the sim's counter), "
    << stale_stops << " stale-sensor stops (controllers)\n";
  r << "sim: t=" << fleet.sim_s() << " s, real-time factor after the warm-up: min " << fleet.min_rtf() << "\n"
    << "load average at the end: " << bench::load_average() << "\n";
  const bool operator_ok = unanswered_once.empty() && op.unanswered() == 0;
  const bool pass = report.pass && operator_ok && !died && !interrupted;
  if (!operator_ok) r << "FAIL: the operator's commands were not each answered exactly once\n";
  if (died) r << "FAIL: the launcher exited before the end (" << out << "/launch.log)\n";
  r << (interrupted ? "SOAK INTERRUPTED" : pass ? "SOAK PASS" : "SOAK FAIL") << " (samples: " << out << "/samples.csv, launcher output: " << out
    << "/launch.log; launcher " << stopped.status.describe() << ")\n";
  std::ofstream(out + "/report.md") << r.str();
  std::cout << r.str();
  return interrupted ? kInterrupted : pass ? 0 : 1;
}

}  // namespace
}  // namespace usar

int main(int argc, char** argv) {
  usar::Options o;
  usar::cli::ArgParser parser(
      "usage: usar_soak [--robots 50] [--minutes 30] [--sample S] [--warmup-minutes W] [--period S]\n"
      "                 [--journal-kib K] [--domain N] [--profile P] [--out DIR] [--set key=value]...\n"
      "       usar_soak --report samples.csv [--warmup-minutes W] [--journal-kib K]",
      "The whole system in real time under a scripted operator; RSS, deadline misses and journal sizes sampled;\n"
      "PASS/FAIL at the end (exit 0 / 1; 2 usage, 3 the fleet did not come up, 130 interrupted: Ctrl-C or SIGTERM\n"
      "stops the services and reports what was sampled).");
  parser.option("--robots", "N", "robots (50)", o.robots)
      .option("--minutes", "M", "minutes measured after the fleet is up (30)", o.minutes)
      .option("--sample", "S", "seconds between samples (10)", o.sample_s)
      .option("--warmup-minutes", "W", "RSS and misses are compared from here on (2)", o.warmup_minutes)
      .option("--period", "S", "seconds between the operator's actions (1)", o.period_s)
      .option("--journal-kib", "K", "both journals' compaction threshold, KiB (256)", o.journal_kib)
      .option("--domain", "N", "DDS domain, not 0 (USAR_DOMAIN, else 43)", o.domain)
      .option("--profile", "P", "profile (default)", o.profile)
      .option("--out", "DIR", "working directory: journals, samples.csv, launch.log, report.md (soak-out)", o.out)
      .option("--report", "FILE", "only print the verdict of a samples.csv written before (with --warmup-minutes, --journal-kib)",
              o.report)
      .repeated("--set", "key=value", "a profile override", o.sets);
  try {
    if (!parser.parse(argc, argv)) return 0;
    if (o.domain < 0) o.domain = usar::bench::domain_from_env(43);
    if (o.domain == 0) throw usar::cli::UsageError("--domain: use a domain other than 0 (the soak starts a whole system on it)");
    if (o.robots < 1 || o.minutes <= 0 || o.sample_s <= 0 || o.period_s <= 0 || o.warmup_minutes < 0 ||
        o.warmup_minutes >= o.minutes || o.journal_kib < 4)
      throw usar::cli::UsageError(
          "--robots >= 1, --minutes > 0, --sample > 0, --period > 0, 0 <= --warmup-minutes < --minutes, --journal-kib >= 4");
    if (o.out.empty()) o.out = "soak-out";
    if (!std::getenv("USAR_BUILD_DIR"))
      setenv("USAR_BUILD_DIR", std::filesystem::absolute(argv[0]).parent_path().parent_path().c_str(), 1);
  } catch (const usar::cli::UsageError& e) {
    std::fprintf(stderr, "usar_soak: %s\n%s\n", e.what(), parser.synopsis().c_str());
    return 2;
  }
  try {
    return o.report.empty() ? usar::run(o) : usar::report_only(o);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "usar_soak: %s\n", e.what());
    return 1;
  }
}
