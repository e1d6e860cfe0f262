// usar_trials: runs a study (trials/config/*.yaml) of the thesis's chapter-5
// experiment headless and writes a results folder: one CSV per trial, the
// aggregate tables, SVG plots and a one-page report.
//
//   usar_trials [--study thesis|quick|fleet_sweep|robustness|FILE] [--out DIR] [--parallel N]
//               [--domain-base N] [--report-only] [--keep-logs]
//
// Each trial is the real system on its own DDS domain, in lockstep: usar_sim
// (the trial's world file), one usar_controller hosting every robot,
// usar_intervention, usar_bridge (network servers off) and, for teleoperated
// and blending trials, usar_operator (the simulated operator, which sees only
// what the console shows). The runner itself reads ground truth
// (rt/usar/truth/robots: poses and the commands the sim applied), the bridge's victim registry
// and interaction counts, and computes the metrics (trials/core/metrics.h).
#include <signal.h>
#include <unistd.h>
#include <usar_idl/controlPubSubTypes.h>
#include <usar_idl/operatorPubSubTypes.h>
#include <usar_idl/simPubSubTypes.h>
#include <usar_idl/victimsPubSubTypes.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <condition_variable>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <sstream>
#include <thread>

#include "common/core/log.h"
#include "common/dds/convert.h"
#include "common/dds/endpoint.h"
#include "common/lockstep/whole_ticks.h"
#include "common/process/child_process.h"
#include "system/node/node_main.h"
#include "system/profile/profile.h"
#include "sim_service/config/world_yaml.h"
#include "sim_service/core/difficulty.h"
#include "sim_service/core/generator.h"
#include "sim_service/core/trial_selection.h"
#include "trials/config/trials_yaml.h"
#include "trials/core/metrics.h"
#include "trials/core/report.h"
#include "trials/core/study.h"

namespace {

namespace fs = std::filesystem;
namespace msg = usar_msgs::msg::dds_;
namespace udds = usar::dds;
using namespace usar;
using namespace usar::trials;
using Clock = std::chrono::steady_clock;

constexpr const char* kUsage =
    "usage: usar_trials [--study thesis|quick|fleet_sweep|robustness|FILE] [--out DIR] [--parallel N]\n"
    "                   [--domain-base N | --domains A,B] [--report-only] [--keep-logs]\n"
    "Runs a study of the thesis's chapter-5 experiment (lockstep, headless) and writes\n"
    "DIR (default results/<study>): trials/*.csv, tables.md, plots/*.svg, report.md.";

std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted.store(true); }

fs::path self_dir() { return fs::read_symlink("/proc/self/exe").parent_path(); }

std::string trials_config_dir() {
  if (const char* d = std::getenv("USAR_TRIALS_CONFIG_DIR")) return d;
  return USAR_TRIALS_CONFIG_DIR;
}

std::string resolve_study(const std::string& s) {
  if (s.find('/') != std::string::npos || (s.size() > 5 && s.substr(s.size() - 5) == ".yaml")) return s;
  return (fs::path(trials_config_dir()) / (s + ".yaml")).string();
}

/// A child process with its output in a log file, in its own process group.
class Child {
 public:
  Child(const std::string& name, const fs::path& program, const std::vector<std::string>& args, const fs::path& cwd,
        const fs::path& log)
      : name_(name), process_(options(program, args, cwd, log)) {}

  /// Still running? (reaps it if not)
  bool running() { return process_.running(); }
  /// SIGTERM, then SIGKILL after `grace_s`.
  void stop(double grace_s) {
    process_.stop(std::chrono::duration_cast<std::chrono::milliseconds>(std::chrono::duration<double>(grace_s)));
  }
  /// Asks it to exit (SIGTERM) without waiting.
  void terminate() { process_.request_stop(); }
  /// Waits for it to exit until `deadline`, then kills it (and its process group).
  void wait_or_kill(Clock::time_point deadline) { process_.wait_or_kill(deadline); }
  const std::string& name() const { return name_; }
  std::string exit_description() const {
    return process_.exit_status() ? process_.exit_status()->describe() : std::string();
  }

 private:
  static process::ChildOptions options(const fs::path& program, const std::vector<std::string>& args,
                                       const fs::path& cwd, const fs::path& log) {
    process::ChildOptions o;
    o.argv.push_back(program.string());
    o.argv.insert(o.argv.end(), args.begin(), args.end());
    o.working_dir = cwd.string();
    o.output = process::OutputMode::kFile;
    o.output_file = log.string();
    // A crashing service leaves a core dump next to its log (kept for failed trials),
    // where the system's core_pattern allows it.
    o.core_dumps = true;
    return o;
  }

  std::string name_;
  process::ChildProcess process_;
};

/// Live figures of the running trials, for the progress bar.
struct Progress {
  std::mutex mutex;
  int done = 0, total = 0, failed = 0;
  double sim_done_s = 0.0;            ///< sim seconds of finished trials
  std::map<int, double> running_sim;  ///< slot -> sim seconds of its running trial
  double trial_wall_sum = 0.0;
};

struct Runner {
  StudyConfig study;
  fs::path out;
  int domain_base = 120;
  std::vector<int> domains;  ///< explicit domain per slot (tests), else domain_base + slot
  bool keep_logs = false;
  fs::path bin;
  int operator_every_ticks = 5;  ///< the operator profile's decision period in ticks (main sets it)
  Progress progress;

  TrialResult run_trial(const TrialSpec& t, int slot) {
    TrialResult result;
    result.spec = t;
    const auto t0 = Clock::now();
    const fs::path dir = out / "logs" / t.id;
    fs::create_directories(dir);
    const int domain = domains.empty() ? domain_base + slot : domains[static_cast<std::size_t>(slot) % domains.size()];
    // What this trial sets over the study's profile, as a profile layer every process loads.
    const std::string layer_file = fs::absolute(dir / "trial.yaml").string();
    write_trial_layer(trial_layer(t, domain, operator_every_ticks), fs::absolute(resolve_profile_path(study.profile)).string(),
                      layer_file);
    const std::vector<std::string> common{"--profile", layer_file};
    const Profile profile = load_profile(layer_file);
    const std::string stats_file = fs::absolute(dir / "operator_stats.yaml").string();
    const sim::World world = sim::load_world(t.world_file);

    MetricsRecorder::Params mp;
    mp.coverage.range_m = profile.sim.camera.identify_range_m;
    mp.coverage.fov_rad = profile.sim.camera.fov_deg * M_PI / 180.0;
    MetricsRecorder recorder(world, mp);
    std::mutex mutex;
    RegistryHistory registry;  // every version of every record (the rows are scored from it at the end)
    InteractionHistory interactions;  // likewise the operator's interaction counts
    std::vector<Tick> sample_ticks;  // the truth tick each row of result.samples was taken at
    SimTime now;
    std::uint64_t timeouts = 0;
    const double tick_s = profile.sim.clock.tick_s;

    udds::Participant p(profile.dds, profile.qos, profile.time_scale(), "usar_trials_" + std::to_string(slot));
    // Metrics are taken at tick boundaries of the truth stream: once every robot's sample of tick
    // k is here (WholeTicks hands them out in tick order), tick k has been observed and nothing
    // later, so the rows and the halt are the same in every run of a deterministic trial (they
    // used to be taken when the clock said so, with whatever truth had arrived by then).
    const double halt = study.halting_coverage(t.level);
    double next_sample = 0.0;
    bool finished = false;  // halted on coverage or reached the duration (guarded by mutex)
    auto close_tick = [&](Tick k) {
      const double ts = static_cast<double>(k) * tick_s;
      const bool reached = recorder.coverage() >= halt;
      const bool over = ts >= study.duration_s - 1e-6;
      if (ts + 1e-6 >= next_sample || reached || over) {
        result.samples.push_back(recorder.sample((reached || over) ? std::min(ts, study.duration_s) : next_sample));
        sample_ticks.push_back(k);
        while (next_sample <= ts + 1e-6) next_sample += study.sample_period_s;
      }
      if (reached || over) {
        finished = true;
        result.halted_on_coverage = reached && !over;
        result.sim_s = ts;
      }
    };
    udds::Reader<msg::GroundTruthRobot_PubSubType>::Options to;
    // Durable in lockstep at both ends (the topic table): the sim starts once its writer has
    // matched this reader, but this side may match a moment later. The first ticks then come from
    // the writer's history (qos.state.history per robot); a volatile reader could miss them, and
    // the first row (coverage at 0 s) differed between runs of the same trial.
    // USAR_TRIALS_TRUTH_DUMP=1: every truth sample to <trial logs>/truth.txt (to compare runs).
    std::unique_ptr<std::FILE, int (*)(std::FILE*)> truth_dump(
        std::getenv("USAR_TRIALS_TRUTH_DUMP") ? std::fopen((dir / "truth.txt").c_str(), "w") : nullptr, &std::fclose);
    // Whole ticks, in tick order, whatever order the samples come in.
    lockstep::WholeTicks<TruthObservation> truth_ticks(profile.robot_ids().size(), 1);
    to.on_sample = [&](const msg::GroundTruthRobot_& g, const auto&) {
      // Tick 0 is skipped: the sim republishes it while it waits for the controllers.
      if (g.tick() == 0) return;
      std::lock_guard<std::mutex> lock(mutex);
      if (finished) return;
      for (const auto& [k, obs] :
           truth_ticks.add(g.tick(), g.robot_id(), {g.robot_id(), udds::from_msg(g.pose()), g.commanded_linear()})) {
        for (const TruthObservation& o : obs) {
          if (truth_dump)
            std::fprintf(truth_dump.get(), "%llu %s %.17g %.17g %.17g\n", static_cast<unsigned long long>(k),
                         o.robot_id.c_str(), o.pose.x, o.pose.y, o.pose.theta);
          recorder.on_robot_tick(o.robot_id, o.pose, o.commanded_linear, tick_s);
        }
        close_tick(k);
        if (finished) break;
      }
    };
    udds::Reader<msg::GroundTruthRobot_PubSubType> truth_r(p, udds::topic::kTruthRobots, to);
    udds::Reader<msg::VictimRecord_PubSubType>::Options vo;
    // Every version (the topic table keeps them in lockstep, for the controllers too).
    vo.on_sample = [&](const msg::VictimRecord_& v, const auto&) {
      std::lock_guard<std::mutex> lock(mutex);
      const RegistryRecord r = udds::from_msg(v);
      RegistryEntry e;
      e.position = r.position;
      e.label = r.label;
      registry.add(r.victim_id, tick_at(udds::decided_at(v), tick_s), e);
    };
    udds::Reader<msg::VictimRecord_PubSubType> reg_r(p, udds::topic::kVictimRegistry, vo);
    udds::Reader<msg::InteractionCounts_PubSubType>::Options io;
    io.on_sample = [&](const msg::InteractionCounts_& c, const auto&) {
      std::map<std::string, std::uint64_t> by_kind;
      for (const auto& k : c.counts()) by_kind[k.kind()] += k.count();
      std::lock_guard<std::mutex> lock(mutex);
      interactions.add(tick_at(udds::from_msg(c.stamp()), tick_s), c.total(), by_kind);
      recorder.set_interactions(c.total(), std::move(by_kind));
    };
    udds::Reader<msg::InteractionCounts_PubSubType> int_r(p, udds::topic::kInteractions, io);
    udds::Reader<msg::SimClock_PubSubType>::Options ko;
    ko.on_sample = [&](const msg::SimClock_& c, const auto&) {
      std::lock_guard<std::mutex> lock(mutex);
      now = udds::from_msg(c.stamp());
      timeouts = c.lockstep_timeouts();
    };
    udds::Reader<msg::SimClock_PubSubType> clock_r(p, udds::topic::kClock, ko);

    // The system, in the order it needs to come up (the sim waits for the controllers in lockstep).
    std::vector<std::unique_ptr<Child>> children;
    auto spawn = [&](const std::string& name, const std::string& program, std::vector<std::string> args) {
      children.push_back(std::make_unique<Child>(name, bin / program, args, dir, dir / (name + ".log")));
    };
    {
      std::string robots;
      for (const auto& id : profile.robot_ids()) robots += (robots.empty() ? "" : ",") + id;
      auto ctl = common;
      ctl.insert(ctl.end(), {"--robots", robots});
      spawn("intervention", "usar_intervention", common);
      spawn("hmi", "usar_bridge", common);
      if (t.system != ControlSystem::kAutonomous) {
        auto op = common;
        op.insert(op.end(), {"--operator", study.operator_file, "--policy",
                             t.system == ControlSystem::kTeleoperated ? "teleoperated" : "blending", "--seed",
                             std::to_string(t.seed), "--stats", stats_file});
        spawn("operator", "usar_operator", op);
      }
      spawn("controller", "usar_controller", ctl);
      spawn("sim", "usar_sim", common);
    }

    bool done = false;
    while (!done) {
      std::this_thread::sleep_for(std::chrono::milliseconds(5));
      if (g_interrupted) {
        result.failed = true;
        result.failure = "interrupted";
        break;
      }
      for (auto& c : children)
        if (!c->running()) {
          result.failed = true;
          result.failure = c->name() + " " + c->exit_description() + " (log: " + (dir / (c->name() + ".log")).string() + ")";
        }
      if (result.failed) break;
      if (std::chrono::duration<double>(Clock::now() - t0).count() > study.trial_timeout_s) {
        result.failed = true;
        result.failure = "did not finish within " + std::to_string(static_cast<int>(study.trial_timeout_s)) + " s of wall time";
        break;
      }
      std::lock_guard<std::mutex> lock(mutex);
      const double sim_s = now.seconds();
      {
        std::lock_guard<std::mutex> pl(progress.mutex);
        progress.running_sim[slot] = sim_s;
      }
      if (finished) {
        result.lockstep_timeouts = timeouts;
        result.truth_ticks_incomplete = truth_ticks.incomplete();
        done = true;
      }
    }
    // Stop the sim first (no more ticks), then the rest at once (each takes a while to leave DDS).
    children.back()->stop(3.0);
    for (auto& c : children) c->terminate();
    const auto deadline = Clock::now() + std::chrono::seconds(3);
    for (auto& c : children) c->wait_or_kill(deadline);
    {
      // Every record is here now: each row's victims, from what the registry said at that
      // row's tick (a record decided by then may have arrived after the row was taken), and its
      // interactions, from the counts as of that tick (the same reason).
      std::lock_guard<std::mutex> lock(mutex);
      for (std::size_t i = 0; i < result.samples.size() && i < sample_ticks.size(); ++i) {
        recorder.score_victims(registry.as_of(sample_ticks[i]), result.samples[i]);
        interactions.apply_as_of(sample_ticks[i], result.samples[i]);
      }
    }
    // What the operator wrote at its exit (none if it did not get there: the trial failed then).
    if (t.system != ControlSystem::kAutonomous && fs::exists(stats_file)) {
      const OperatorStats stats = load_operator_stats(stats_file);
      result.operator_commands = stats.commands;
      result.operator_activity = stats.activity;
    }
    result.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    if (!result.failed && !keep_logs) fs::remove_all(dir);
    return result;
  }
};

/// Generates each level's candidates and chooses its trial set (thesis 5.3.3);
/// writes one world file per (world, fleet size). Returns level -> world names.
std::map<double, std::vector<std::string>> prepare_worlds(const StudyConfig& s, const Profile& base,
                                                          const fs::path& world_dir, std::ostream& log) {
  fs::create_directories(world_dir);
  std::map<double, std::vector<std::string>> chosen;
  for (double level : s.coverage_levels) {
    std::vector<sim::CandidateWorld> candidates;
    for (int k = 0; k < s.candidates_per_level; ++k) {
      sim::CandidateWorld c;
      sim::GeneratorConfig g = base.world.generator;
      g.seed = static_cast<std::uint32_t>(s.first_seed + k);
      g.obstacle_coverage = level;
      g.robots = s.robots.front();
      g.real_victims = s.real_victims;
      g.negative_victims = s.negative_victims;
      c.seed = g.seed;
      try {
        c.world = sim::generate_world(g);
        c.difficulty = sim::evaluate_difficulty(c.world, base.world.difficulty);
        c.generated = true;
      } catch (const sim::GenerationError& e) {
        c.error = e.what();
      }
      candidates.push_back(std::move(c));
    }
    sim::SelectionConfig sel;
    sel.choose = s.worlds_per_level;
    sel.band = s.selection_band;
    const sim::Selection selection = sim::select_trial_set(candidates, sel);
    log << "coverage " << level * 100 << " %: local minima median " << selection.median << ", band " << selection.low
        << ".." << selection.high << "; chosen seeds:";
    for (std::size_t i : selection.chosen) {
      const auto& c = candidates[i];
      log << " " << c.seed;
      chosen[level].push_back(c.world.name);
      for (int robots : s.robots) {
        sim::GeneratorConfig g = base.world.generator;
        g.seed = c.seed;
        g.obstacle_coverage = level;
        g.robots = robots;
        g.real_victims = s.real_victims;
        g.negative_victims = s.negative_victims;
        sim::World w = robots == s.robots.front() ? c.world : sim::generate_world(g);
        w.name = c.world.name;
        sim::save_world(w, (world_dir / (c.world.name + "_r" + std::to_string(robots) + ".yaml")).string());
      }
    }
    log << "\n";
  }
  return chosen;
}

std::string bar(double fraction, int width) {
  const int n = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * width));
  return std::string(static_cast<std::size_t>(n), '#') + std::string(static_cast<std::size_t>(width - n), '.');
}

std::string mmss(double s) {
  char b[32];
  const int t = static_cast<int>(std::max(0.0, s));
  std::snprintf(b, sizeof b, "%d:%02d", t / 60, t % 60);
  return b;
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream o(p);
  o << text;
  if (!o) throw std::runtime_error("could not write " + p.string());
}

std::vector<std::string> write_outputs(const std::vector<TrialResult>& results, const StudyConfig& s,
                                       const fs::path& out) {
  write_file(out / "tables.md", tables_markdown(results, s));
  std::vector<std::string> plots;
  for (double level : s.coverage_levels)
    for (Metric m : {Metric::kCoverage, Metric::kVictims, Metric::kThesisInteractions, Metric::kTimeImmobile}) {
      char name[96];
      std::snprintf(name, sizeof name, "plots/%s_c%02d.svg", trials::name(m), static_cast<int>(std::lround(level * 100)));
      write_file(out / name, plot_svg(results, s, level, m));
      plots.push_back(name);
    }
  return plots;
}

}  // namespace

int main(int argc, char** argv) {
  return node::run("trials", [&] {
    std::string study_name = "thesis", out_dir;
    int parallel = 0, domain_base = 120;
    std::vector<int> domains;
    bool report_only = false, keep_logs = false;
    cli::ArgParser parser(kUsage);
    parser.option("--study", "thesis|quick|fleet_sweep|robustness|FILE", "the study (default: thesis)", study_name)
        .flag("--quick", "the same as --study quick", [&] { study_name = "quick"; })
        .option("--out", "DIR", "the results folder (default: results/<study>)", out_dir)
        .option("--parallel", "N", "trials run at once (default: the study's)", parallel)
        .option("--domain-base", "N", "parallel slot s runs its trials on DDS domain N + s (default: 120)", domain_base)
        .option("--domains", "A,B", "the DDS domain of each parallel slot (instead of --domain-base)",
                [&](const std::string& v) {
                  for (const auto& d : cli::split_list(v)) domains.push_back(cli::to_int(d));
                })
        .flag("--report-only", "rewrite the tables, plots and report from DIR/trials/*.csv", report_only)
        .flag("--keep-logs", "keep every trial's logs (failed trials keep theirs anyway)", keep_logs);
    if (!parser.parse(argc, argv)) return 0;
    Runner r;
    r.study = load_study(resolve_study(study_name));
    if (parallel > 0) r.study.parallel = parallel;
    r.out = out_dir.empty() ? fs::path("results") / r.study.name : fs::path(out_dir);
    r.domain_base = domain_base;
    r.domains = domains;
    if (!domains.empty()) r.study.parallel = std::min<int>(r.study.parallel, static_cast<int>(domains.size()));
    // Each trial names its own domain (dds.domain in its trial.yaml); a USAR_DOMAIN in the
    // environment would override that and put every trial on one domain.
    unsetenv("USAR_DOMAIN");
    r.keep_logs = keep_logs;
    r.bin = self_dir();
    if (r.study.operator_file.empty()) r.study.operator_file = (fs::path(trials_config_dir()) / "operator.yaml").string();
    r.study.operator_file = fs::absolute(r.study.operator_file).string();
    // Fail now, not in the first trial; the sim waits for the operator at its decision ticks.
    const OperatorProfile operator_profile = load_operator_profile(r.study.operator_file);
    const double tick_s = load_profile(r.study.profile, {}).sim.clock.tick_s;
    r.operator_every_ticks = std::max(1, static_cast<int>(std::lround(operator_profile.decision_period_s / tick_s)));
    std::string command = "usar_trials";
    for (int i = 1; i < argc; ++i) command += std::string(" ") + argv[i];

    std::vector<TrialResult> results;
    const auto t0 = Clock::now();
    if (report_only) {
      for (const auto& e : fs::directory_iterator(r.out / "trials")) {
        std::ifstream in(e.path());
        std::stringstream ss;
        ss << in.rdbuf();
        results.push_back(parse_trial_csv(ss.str(), e.path().string()));
      }
      std::sort(results.begin(), results.end(), [](const auto& a, const auto& b) { return a.spec.id < b.spec.id; });
    } else {
      fs::create_directories(r.out / "trials");
      signal(SIGINT, on_signal);
      signal(SIGTERM, on_signal);
      const Profile base = load_profile(r.study.profile);
      std::cout << "study '" << r.study.name << "': choosing worlds\n" << std::flush;
      const auto worlds = prepare_worlds(r.study, base, r.out / "worlds", std::cout);
      const auto plan = plan_trials(r.study, worlds, (r.out / "worlds").string());
      results.resize(plan.size());
      r.progress.total = static_cast<int>(plan.size());
      std::cout << plan.size() << " trials, " << r.study.parallel << " in parallel; results in " << r.out.string()
                << "\n" << std::flush;
      const auto order = execution_order(plan);
      std::atomic<std::size_t> next{0};
      std::vector<std::thread> workers;
      for (int slot = 0; slot < r.study.parallel; ++slot)
        workers.emplace_back([&, slot] {
          for (std::size_t k; (k = next.fetch_add(1)) < order.size() && !g_interrupted;) {
            const std::size_t i = order[k];
            try {
              results[i] = r.run_trial(plan[i], slot);
            } catch (const std::exception& e) {  // e.g. a world file that cannot be read: this trial fails, not the study
              results[i] = TrialResult{};
              results[i].spec = plan[i];
              results[i].failed = true;
              results[i].failure = e.what();
            }
            write_file(r.out / "trials" / (plan[i].id + ".csv"), trial_csv(results[i]));
            std::lock_guard<std::mutex> lock(r.progress.mutex);
            ++r.progress.done;
            r.progress.failed += results[i].failed ? 1 : 0;
            r.progress.sim_done_s += results[i].sim_s;
            r.progress.trial_wall_sum += results[i].wall_s;
            r.progress.running_sim.erase(slot);
            if (results[i].failed) std::cerr << "\ntrial " << plan[i].id << " failed: " << results[i].failure << "\n";
          }
        });
      const bool tty = isatty(1) != 0;
      auto last_line = Clock::now() - std::chrono::seconds(60);
      for (;;) {
        bool finished;
        std::string line;
        {
          std::lock_guard<std::mutex> lock(r.progress.mutex);
          finished = r.progress.done == r.progress.total || g_interrupted;
          double sim = r.progress.sim_done_s;
          for (const auto& [s, v] : r.progress.running_sim) sim += v;
          const double wall = std::chrono::duration<double>(Clock::now() - t0).count();
          const double per_trial = r.progress.done > 0 ? r.progress.trial_wall_sum / r.progress.done : 0.0;
          const double left = per_trial * (r.progress.total - r.progress.done) / r.study.parallel;
          char b[256];
          std::snprintf(b, sizeof b, "[%s] %d/%d trials%s  sim %.0fx real time  elapsed %s  left %s",
                        bar(static_cast<double>(r.progress.done) / std::max(1, r.progress.total), 30).c_str(),
                        r.progress.done, r.progress.total,
                        r.progress.failed ? (" (" + std::to_string(r.progress.failed) + " failed)").c_str() : "",
                        wall > 0 ? sim / wall : 0.0, mmss(wall).c_str(),
                        r.progress.done > 0 ? ("~" + mmss(left)).c_str() : "?");
          line = b;
        }
        if (tty) {
          std::cout << "\r" << line << std::flush;
        } else if (finished || Clock::now() - last_line > std::chrono::seconds(15)) {
          std::cout << line << "\n" << std::flush;
          last_line = Clock::now();
        }
        if (finished) break;
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
      }
      for (auto& w : workers) w.join();
      if (tty) std::cout << "\n";
      if (g_interrupted) throw std::runtime_error("interrupted; finished trials are in " + (r.out / "trials").string());
    }
    RunInfo info;
    info.wall_s = std::chrono::duration<double>(Clock::now() - t0).count();
    for (const auto& x : results) info.sim_s += x.sim_s;
    if (report_only) {
      info.wall_s = 0;
      for (const auto& x : results) info.wall_s += x.wall_s / std::max(1, r.study.parallel);
    }
    info.parallel = r.study.parallel;
    info.command = command;
    info.plots = write_outputs(results, r.study, r.out);
    write_file(r.out / "report.md", report_markdown(results, r.study, info));
    int failed = 0;
    for (const auto& x : results) failed += x.failed ? 1 : 0;
    std::cout << "report: " << (r.out / "report.md").string() << " (" << results.size() << " trials, " << failed
              << " failed, " << static_cast<int>(info.wall_s) << " s)\n";
    for (const auto& f : thesis_findings(results, r.study))
      if (f.scope == "all worlds") std::cout << "  " << (f.holds ? "holds:      " : "not shown:  ") << f.claim << " - " << f.evidence << "\n";
    return failed == 0 ? 0 : 3;
  });
}
