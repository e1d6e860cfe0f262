#include "trials/core/findings.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <tuple>

#include "trials/core/sample_stats.h"
#include "trials/core/wilcoxon.h"

namespace usar::trials {

namespace {

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, std::fabs(v) >= 100 ? "%.0f" : "%.1f", v);
  return b;
}

/// What makes two trials a pair: the same world under the same conditions.
using PairKey = std::tuple<std::string, std::uint32_t, int, double>;
PairKey key_of(const TrialSpec& t) { return {t.world, t.seed, t.robots, t.laser_noise_sd_m}; }

using Scope = std::pair<std::string, std::function<bool(const TrialResult&)>>;

std::vector<Scope> scopes_of(const StudyConfig& s) {
  std::vector<Scope> scopes;
  for (double level : s.coverage_levels) {
    char b[32];
    std::snprintf(b, sizeof b, "%g %% worlds", level * 100);
    scopes.emplace_back(b, [level](const TrialResult& r) { return std::fabs(r.spec.level - level) < 1e-9; });
  }
  scopes.emplace_back("all worlds", [](const TrialResult&) { return true; });
  return scopes;
}

/// Final values of one system's trials in scope, by pair key.
std::map<PairKey, double> finals(const std::vector<TrialResult>& results, ControlSystem sys, Metric m, double duration_s,
                                 const std::function<bool(const TrialResult&)>& in_scope) {
  std::map<PairKey, double> out;
  for (const auto& r : results)
    if (r.spec.system == sys && !r.failed && !r.samples.empty() && in_scope(r))
      out[key_of(r.spec)] = value_at(r, m, duration_s);
  return out;
}

bool has(const StudyConfig& s, ControlSystem sys) {
  return std::find(s.control_systems.begin(), s.control_systems.end(), sys) != s.control_systems.end();
}

double final_mean(const std::vector<TrialResult>& results, ControlSystem sys, Metric m, double level, double duration_s) {
  std::vector<double> v;
  for (const auto& [k, x] :
       finals(results, sys, m, duration_s, [level](const TrialResult& r) { return std::fabs(r.spec.level - level) < 1e-9; }))
    v.push_back(x);
  return mean_sd(v).mean;
}

}  // namespace

std::vector<Finding> thesis_findings(const std::vector<TrialResult>& results, const StudyConfig& s) {
  using CS = ControlSystem;
  struct Claim {
    const char* text;
    CS better, worse;
    Metric metric;
    bool higher_is_better;
  };
  const Claim claims[] = {
      {"teleoperation covers more of the environment than blending", CS::kTeleoperated, CS::kBlending,
       Metric::kCoverage, true},
      {"blending covers more of the environment than autonomy", CS::kBlending, CS::kAutonomous, Metric::kCoverage, true},
      {"teleoperation covers more of the environment than autonomy", CS::kTeleoperated, CS::kAutonomous,
       Metric::kCoverage, true},
      {"blending identifies more victims correctly than teleoperation", CS::kBlending, CS::kTeleoperated,
       Metric::kVictims, true},
      {"blending identifies more victims correctly than autonomy", CS::kBlending, CS::kAutonomous, Metric::kVictims,
       true},
      {"teleoperation identifies more victims correctly than autonomy", CS::kTeleoperated, CS::kAutonomous,
       Metric::kVictims, true},
      {"blending spends less time immobile than autonomy", CS::kBlending, CS::kAutonomous, Metric::kTimeImmobile,
       false},
      {"teleoperation spends less time immobile than blending", CS::kTeleoperated, CS::kBlending,
       Metric::kTimeImmobile, false},
      {"blending needs fewer operator interactions than teleoperation", CS::kBlending, CS::kTeleoperated,
       Metric::kThesisInteractions, false},
  };
  std::vector<Finding> out;
  for (const Claim& c : claims) {
    if (!has(s, c.better) || !has(s, c.worse)) continue;
    for (const auto& [scope, in_scope] : scopes_of(s)) {
      const auto a = finals(results, c.better, c.metric, s.duration_s, in_scope);
      const auto b = finals(results, c.worse, c.metric, s.duration_s, in_scope);
      std::vector<double> va, vb, xa, xb;  // paired values, and the same oriented so that "greater" is the thesis's direction
      for (const auto& [k, v] : a)
        if (auto it = b.find(k); it != b.end()) {
          va.push_back(v);
          vb.push_back(it->second);
          xa.push_back(c.higher_is_better ? v : -v);
          xb.push_back(c.higher_is_better ? it->second : -it->second);
        }
      if (xa.empty()) continue;
      const SignedRankResult t = signed_rank_greater(xa, xb);
      Finding f;
      f.claim = c.text;
      f.scope = scope;
      f.pairs = t.pairs;
      f.p = t.p_greater;
      f.holds = t.p_greater < kFindingAlpha;
      f.effect = t.rank_biserial;
      f.median_difference = t.median_difference;
      const MeanSd better = mean_sd(va), worse = mean_sd(vb);
      f.mean_better = better.mean;
      f.sd_better = better.sd;
      f.mean_worse = worse.mean;
      f.sd_worse = worse.sd;
      f.evidence = std::string(name(c.better)) + " " + fmt(f.mean_better) + " +/- " + fmt(f.sd_better) + " vs " +
                   name(c.worse) + " " + fmt(f.mean_worse) + " +/- " + fmt(f.sd_worse) + " (" + title(c.metric) +
                   ", at " + fmt(s.duration_s / 60) + " min; " + std::to_string(f.pairs) +
                   " paired worlds, median difference " + fmt(f.median_difference) + " in the thesis's direction, "
                   "signed-rank p = " + p_text(f.p) + ", r = " + fmt(f.effect) + ")";
      out.push_back(std::move(f));
    }
  }
  return out;
}

std::vector<ShapeCheck> thesis_shape_checks(const std::vector<TrialResult>& results, const StudyConfig& s) {
  using CS = ControlSystem;
  std::vector<ShapeCheck> out;
  std::vector<double> levels = s.coverage_levels;
  std::sort(levels.begin(), levels.end());
  auto lv = [](double l) {
    char b[16];
    std::snprintf(b, sizeof b, "%g %%", l * 100);
    return std::string(b);
  };
  if (has(s, CS::kAutonomous) && levels.size() >= 2) {
    std::vector<double> im;
    std::string measured;
    bool rising = true;
    for (double l : levels) {
      im.push_back(final_mean(results, CS::kAutonomous, Metric::kTimeImmobile, l, s.duration_s));
      if (im.size() > 1 && im.back() <= im[im.size() - 2]) rising = false;
      measured += (measured.empty() ? "" : ", ") + lv(l) + ": " + fmt(im.back()) + " s";
    }
    out.push_back({"autonomous time immobile rises with obstacle coverage", rising, measured});
    const double lo = im.front(), hi = im.back();
    const bool top_is_20 = std::fabs(levels.back() - 0.20) < 1e-9, low_is_5 = std::fabs(levels.front() - 0.05) < 1e-9;
    if (top_is_20) out.push_back({"autonomous time immobile at 20 % >= 1,000 robot-seconds per trial", hi >= 1000.0, fmt(hi) + " s"});
    if (top_is_20 && low_is_5)
      out.push_back({"autonomous time immobile at 20 % >= 4x its 5 % value", hi >= 4.0 * lo,
                     lo > 0 ? fmt(hi / lo) + "x (" + fmt(hi) + " / " + fmt(lo) + " s)" : fmt(hi) + " s vs 0 s"});
  }
  if (has(s, CS::kBlending) && has(s, CS::kTeleoperated)) {
    bool all = true;
    std::string measured;
    for (double l : levels) {
      const double b = final_mean(results, CS::kBlending, Metric::kThesisInteractions, l, s.duration_s);
      const double t = final_mean(results, CS::kTeleoperated, Metric::kThesisInteractions, l, s.duration_s);
      const double ratio = t > 0 ? b / t : 0.0;
      all = all && t > 0 && ratio >= 0.10 && ratio <= 0.80;
      measured += (measured.empty() ? "" : ", ") + lv(l) + ": " + fmt(100 * ratio) + " % (" + fmt(b) + " / " + fmt(t) + ")";
    }
    out.push_back({"blending interactions between 10 % and 80 % of teleoperation's at every level", all, measured});
  }
  return out;
}

std::string p_text(double p) {
  char b[32];
  std::snprintf(b, sizeof b, p < 0.001 ? "%.1e" : "%.3f", p);
  return b;
}

std::string verdict(const Finding& f) {
  return std::string(f.holds ? "yes" : "not shown") + " (p = " + p_text(f.p) + ")";
}

}  // namespace usar::trials
