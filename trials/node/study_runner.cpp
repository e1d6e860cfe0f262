#include "trials/node/study_runner.h"

#include <signal.h>
#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <iostream>
#include <sstream>
#include <stdexcept>
#include <thread>

#include "common/process/child_process.h"
#include "sim_service/config/world_yaml.h"
#include "trials/config/trials_yaml.h"
#include "trials/core/report.h"
#include "trials/core/world_choice.h"

namespace usar::trials {

namespace fs = std::filesystem;
using Clock = std::chrono::steady_clock;

namespace {

std::atomic<bool> g_interrupted{false};
void on_signal(int) { g_interrupted.store(true); }

// system/security/usar-security (the source tree's, or USAR_SECURITY_SCRIPT).
std::string security_script() {
  if (const char* s = std::getenv("USAR_SECURITY_SCRIPT")) return s;
  return USAR_SECURITY_SCRIPT;
}

void write_file(const fs::path& p, const std::string& text) {
  fs::create_directories(p.parent_path());
  std::ofstream o(p);
  o << text;
  if (!o) throw std::runtime_error("could not write " + p.string());
}

}  // namespace

void StudyProgress::running(int slot, double sim_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  running_sim_[slot] = sim_s;
}

void StudyProgress::finished(int slot, const TrialResult& r) {
  std::lock_guard<std::mutex> lock(mutex_);
  ++figures_.done;
  figures_.failed += r.failed ? 1 : 0;
  figures_.sim_s += r.sim_s;
  figures_.trial_wall_sum += r.wall_s;
  running_sim_.erase(slot);
  if (r.failed) std::cerr << "\ntrial " << r.spec.id << " failed: " << r.failure << "\n";
}

ProgressFigures StudyProgress::figures() const {
  std::lock_guard<std::mutex> lock(mutex_);
  ProgressFigures f = figures_;
  for (const auto& [slot, sim_s] : running_sim_) f.sim_s += sim_s;
  return f;
}

StudyRunner::StudyRunner(const StudyOptions& options) : options_(options) {
  StudyConfig& study = settings_.study;
  study = load_study(study_file(options.study, options.config_dir));
  slots_ = slot_plan(study.parallel, options.parallel, options.domain_base, options.domains);
  study.parallel = slots_.parallel;
  settings_.out = options.out.empty() ? fs::path("results") / study.name : fs::path(options.out);
  // Each trial names its own domain (dds.domain in its trial.yaml); a USAR_DOMAIN in the
  // environment would override that and put every trial on one domain.
  unsetenv("USAR_DOMAIN");
  settings_.keep_logs = options.keep_logs;
  settings_.record = options.record;
  settings_.digest = options.digest;
  settings_.bin = fs::read_symlink("/proc/self/exe").parent_path();
  if (study.operator_file.empty()) study.operator_file = (fs::path(options.config_dir) / "operator.yaml").string();
  study.operator_file = fs::absolute(study.operator_file).string();
  // Fail now, not in the first trial; the sim waits for the operator at its decision ticks.
  const OperatorProfile operator_profile = load_operator_profile(study.operator_file);
  const Profile base = load_profile(study.profile, {});
  const double tick_s = base.sim.clock.tick_s;
  // DDS Security: asked for, or the study's profile has it (then its material's folder gets
  // the trials' identities); otherwise the kit is the study's own, in its results folder.
  if (options.secure || base.dds.security.enabled())
    settings_.security_dir =
        fs::absolute(base.dds.security.enabled() ? fs::path(base.dds.security.dir) : settings_.out / "security")
            .lexically_normal()
            .string();
  settings_.operator_every_ticks = decision_every_ticks(operator_profile.decision_period_s, tick_s);
}

int StudyRunner::run() {
  t0_ = Clock::now();
  if (options_.report_only) {
    const std::vector<TrialResult> results = read_results();
    return write_report(results, estimated_wall_s(results, settings_.study.parallel));
  }
  const std::vector<TrialResult> results = run_trials();
  return write_report(results, std::chrono::duration<double>(Clock::now() - t0_).count());
}

std::vector<TrialResult> StudyRunner::read_results() const {
  std::vector<TrialResult> results;
  for (const auto& e : fs::directory_iterator(settings_.out / "trials")) {
    std::ifstream in(e.path());
    std::stringstream ss;
    ss << in.rdbuf();
    results.push_back(parse_trial_csv(ss.str(), e.path().string()));
  }
  sort_by_id(results);
  return results;
}

std::vector<TrialResult> StudyRunner::run_trials() {
  const StudyConfig& study = settings_.study;
  fs::create_directories(settings_.out / "trials");
  signal(SIGINT, on_signal);
  signal(SIGTERM, on_signal);
  const Profile base = load_profile(study.profile);
  std::cout << "study '" << study.name << "': choosing worlds\n" << std::flush;
  const auto worlds = prepare_worlds(base);
  const auto plan = plan_trials(study, worlds, (settings_.out / "worlds").string());
  if (!settings_.security_dir.empty()) make_trials_kit(plan);
  std::vector<TrialResult> results(plan.size());
  StudyProgress progress(static_cast<int>(plan.size()));
  std::cout << plan.size() << " trials, " << study.parallel << " in parallel; results in " << settings_.out.string()
            << "\n" << std::flush;
  TrialQueue queue(execution_order(plan));
  std::vector<std::thread> workers;
  for (int slot = 0; slot < study.parallel; ++slot)
    workers.emplace_back([&, slot] { run_slot(slot, plan, queue, results, progress); });
  show_progress(progress);
  for (auto& w : workers) w.join();
  if (isatty(1) != 0) std::cout << "\n";
  if (g_interrupted) throw std::runtime_error("interrupted; finished trials are in " + (settings_.out / "trials").string());
  return results;
}

/// Generates each level's candidates and chooses its trial set (thesis 5.3.3);
/// writes one world file per (world, fleet size). Returns level -> world names.
std::map<double, std::vector<std::string>> StudyRunner::prepare_worlds(const Profile& base) const {
  const StudyConfig& s = settings_.study;
  const fs::path world_dir = settings_.out / "worlds";
  fs::create_directories(world_dir);
  std::map<double, std::vector<std::string>> chosen;
  for (double level : s.coverage_levels) {
    const LevelWorlds lw = choose_level_worlds(s, base.world.generator, base.world.difficulty, level);
    std::cout << "coverage " << level * 100 << " %: local minima median " << lw.selection.median << ", band "
              << lw.selection.low << ".." << lw.selection.high << "; chosen seeds:";
    for (std::size_t i : lw.selection.chosen) {
      const sim::CandidateWorld& c = lw.candidates[i];
      std::cout << " " << c.seed;
      chosen[level].push_back(c.world.name);
      for (int robots : s.robots)
        sim::save_world(fleet_world(s, base.world.generator, c, level, robots),
                        (world_dir / world_file_name(c.world.name, robots)).string());
    }
    std::cout << "\n";
  }
  return chosen;
}

// The identities of secure trials, once per study and idempotently (usar-security trials-kit):
// one controller identity per robot list of the planned worlds, its grant exactly those robots.
void StudyRunner::make_trials_kit(const std::vector<TrialSpec>& plan) {
  std::vector<std::vector<std::string>> robot_lists;
  for (const TrialSpec& t : plan) {
    std::vector<std::string> ids;
    for (const auto& r : sim::load_world(t.world_file).robots) ids.push_back(r.id);
    robot_lists.push_back(std::move(ids));
  }
  settings_.controller_grants = controller_grants(robot_lists);
  const fs::path log = settings_.out / "logs" / "security.log";
  fs::create_directories(log.parent_path());
  process::ChildOptions o;
  o.argv = {security_script()};
  for (auto& a : trials_kit_args(settings_.security_dir, settings_.controller_grants)) o.argv.push_back(std::move(a));
  o.output = process::OutputMode::kFile;
  o.output_file = log.string();
  std::cout << "DDS Security: the trials' identities in " << settings_.security_dir << " (" << log.string() << ")\n"
            << std::flush;
  process::ChildProcess kit(o);
  const std::optional<process::ExitStatus> status = kit.wait(std::chrono::minutes(5));
  if (!status || !status->clean()) {
    std::ifstream in(log);
    std::stringstream text;
    text << in.rdbuf();
    throw std::runtime_error("could not make the trials' DDS Security material (" + o.argv[0] + ", " +
                             (status ? status->describe() : std::string("did not finish in 5 min")) + "): " + text.str());
  }
}

void StudyRunner::run_slot(int slot, const std::vector<TrialSpec>& plan, TrialQueue& queue,
                           std::vector<TrialResult>& results, StudyProgress& progress) {
  while (!g_interrupted) {
    const std::optional<std::size_t> next = queue.next();
    if (!next) return;
    const std::size_t i = *next;
    try {
      TrialRunner trial(settings_, plan[i], slot, slot_domain(slots_, slot), g_interrupted,
                        [&progress, slot](double sim_s) { progress.running(slot, sim_s); });
      results[i] = trial.run();
    } catch (const std::exception& e) {  // e.g. a world file that cannot be read: this trial fails, not the study
      results[i] = failed_trial(plan[i], e.what());
    }
    write_file(settings_.out / trial_csv_file(plan[i]), trial_csv(results[i]));
    progress.finished(slot, results[i]);
  }
}

void StudyRunner::show_progress(const StudyProgress& progress) const {
  const bool tty = isatty(1) != 0;
  auto last_line = Clock::now() - std::chrono::seconds(60);
  for (;;) {
    const ProgressFigures f = progress.figures();
    const bool finished = f.done == f.total || g_interrupted;
    const std::string line =
        progress_line(f, std::chrono::duration<double>(Clock::now() - t0_).count(), settings_.study.parallel);
    if (tty) {
      std::cout << "\r" << line << std::flush;
    } else if (finished || Clock::now() - last_line > std::chrono::seconds(15)) {
      std::cout << line << "\n" << std::flush;
      last_line = Clock::now();
    }
    if (finished) return;
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
  }
}

int StudyRunner::write_report(const std::vector<TrialResult>& results, double wall_s) const {
  const StudyConfig& s = settings_.study;
  RunInfo info;
  info.wall_s = wall_s;
  info.sim_s = total_sim_s(results);
  info.parallel = s.parallel;
  info.command = options_.command;
  write_file(settings_.out / "tables.md", tables_markdown(results, s));
  for (const PlotFile& p : study_plots(s)) {
    write_file(settings_.out / p.file, plot_svg(results, s, p.level, p.metric));
    info.plots.push_back(p.file);
  }
  write_file(settings_.out / "plots/immobile_by_level.svg", immobile_by_level_svg(results, s));
  info.plots.push_back("plots/immobile_by_level.svg");
  const fs::path report = settings_.out / "report.md";
  write_file(report, report_markdown(results, s, info));
  std::cout << study_summary(report.string(), results, info.wall_s, thesis_findings(results, s));
  return study_exit_code(results);
}

}  // namespace usar::trials
