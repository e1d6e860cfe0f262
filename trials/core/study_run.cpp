#include "trials/core/study_run.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <sstream>

namespace usar::trials {

SlotPlan slot_plan(int study_parallel, int requested, int domain_base, const std::vector<int>& domains) {
  SlotPlan p;
  p.parallel = requested > 0 ? requested : study_parallel;
  p.domain_base = domain_base;
  p.domains = domains;
  if (!domains.empty()) p.parallel = std::min<int>(p.parallel, static_cast<int>(domains.size()));
  return p;
}

int slot_domain(const SlotPlan& plan, int slot) {
  return plan.domains.empty() ? plan.domain_base + slot
                              : plan.domains[static_cast<std::size_t>(slot) % plan.domains.size()];
}

std::optional<std::size_t> TrialQueue::next() {
  const std::size_t k = next_.fetch_add(1);
  if (k >= order_.size()) return std::nullopt;
  return order_[k];
}

int decision_every_ticks(double decision_period_s, double tick_s) {
  return std::max(1, static_cast<int>(std::lround(decision_period_s / tick_s)));
}

std::string study_file(const std::string& s, const std::string& config_dir) {
  if (s.find('/') != std::string::npos || (s.size() > 5 && s.substr(s.size() - 5) == ".yaml")) return s;
  return (std::filesystem::path(config_dir) / (s + ".yaml")).string();
}

TrialResult failed_trial(const TrialSpec& spec, const std::string& why) {
  TrialResult r;
  r.spec = spec;
  r.failed = true;
  r.failure = why;
  return r;
}

std::string exited_failure(const std::string& process, const std::string& exit, const std::string& log_file) {
  return process + " " + exit + " (log: " + log_file + ")";
}

std::string timeout_failure(double trial_timeout_s) {
  return "did not finish within " + std::to_string(static_cast<int>(trial_timeout_s)) + " s of wall time";
}

std::string trial_csv_file(const TrialSpec& spec) { return "trials/" + spec.id + ".csv"; }

std::vector<PlotFile> study_plots(const StudyConfig& s) {
  std::vector<PlotFile> plots;
  for (double level : s.coverage_levels)
    for (Metric m : {Metric::kCoverage, Metric::kVictims, Metric::kThesisInteractions, Metric::kTimeImmobile}) {
      char file[96];
      std::snprintf(file, sizeof file, "plots/%s_c%02d.svg", name(m), static_cast<int>(std::lround(level * 100)));
      plots.push_back({level, m, file});
    }
  return plots;
}

std::string progress_bar(double fraction, int width) {
  const int n = static_cast<int>(std::lround(std::clamp(fraction, 0.0, 1.0) * width));
  return std::string(static_cast<std::size_t>(n), '#') + std::string(static_cast<std::size_t>(width - n), '.');
}

std::string minutes_seconds(double s) {
  char b[32];
  const int t = static_cast<int>(std::max(0.0, s));
  std::snprintf(b, sizeof b, "%d:%02d", t / 60, t % 60);
  return b;
}

std::string progress_line(const ProgressFigures& p, double wall_s, int parallel) {
  const double per_trial = p.done > 0 ? p.trial_wall_sum / p.done : 0.0;
  const double left = per_trial * (p.total - p.done) / parallel;
  char b[256];
  std::snprintf(b, sizeof b, "[%s] %d/%d trials%s  sim %.0fx real time  elapsed %s  left %s",
                progress_bar(static_cast<double>(p.done) / std::max(1, p.total), 30).c_str(), p.done, p.total,
                p.failed ? (" (" + std::to_string(p.failed) + " failed)").c_str() : "",
                wall_s > 0 ? p.sim_s / wall_s : 0.0, minutes_seconds(wall_s).c_str(),
                p.done > 0 ? ("~" + minutes_seconds(left)).c_str() : "?");
  return b;
}

void sort_by_id(std::vector<TrialResult>& results) {
  std::sort(results.begin(), results.end(), [](const auto& a, const auto& b) { return a.spec.id < b.spec.id; });
}

double estimated_wall_s(const std::vector<TrialResult>& results, int parallel) {
  double wall = 0.0;
  for (const auto& r : results) wall += r.wall_s / std::max(1, parallel);
  return wall;
}

double total_sim_s(const std::vector<TrialResult>& results) {
  double sim = 0.0;
  for (const auto& r : results) sim += r.sim_s;
  return sim;
}

int failed_count(const std::vector<TrialResult>& results) {
  int failed = 0;
  for (const auto& r : results) failed += r.failed ? 1 : 0;
  return failed;
}

int study_exit_code(const std::vector<TrialResult>& results) { return failed_count(results) == 0 ? 0 : 3; }

std::string study_summary(const std::string& report_file, const std::vector<TrialResult>& results, double wall_s,
                          const std::vector<Finding>& findings) {
  std::ostringstream o;
  o << "report: " << report_file << " (" << results.size() << " trials, " << failed_count(results) << " failed, "
    << static_cast<int>(wall_s) << " s)\n";
  for (const auto& f : findings)
    if (f.scope == "all worlds")
      o << "  " << (f.holds ? "holds:      " : "not shown:  ") << f.claim << " - " << f.evidence << "\n";
  return o.str();
}

}  // namespace usar::trials
