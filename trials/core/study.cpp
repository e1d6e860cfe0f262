#include "trials/core/study.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <functional>
#include <numeric>

namespace usar::trials {

const char* name(ControlSystem s) {
  switch (s) {
    case ControlSystem::kAutonomous: return "autonomous";
    case ControlSystem::kTeleoperated: return "teleoperated";
    case ControlSystem::kBlending: return "blending";
  }
  return "?";
}

const char* name(Metric m) {
  switch (m) {
    case Metric::kCoverage: return "coverage";
    case Metric::kVictims: return "victims_correct";
    case Metric::kInteractions: return "interactions";
    case Metric::kThesisInteractions: return "thesis_interactions";
    case Metric::kTimeImmobile: return "time_immobile_s";
  }
  return "?";
}

const char* title(Metric m) {
  switch (m) {
    case Metric::kCoverage: return "Environment coverage (%)";
    case Metric::kVictims: return "Victims correctly identified";
    case Metric::kInteractions: return "Operator interactions (all kinds)";
    case Metric::kThesisInteractions: return "Operator interactions (waypoints, gain changes, resets)";
    case Metric::kTimeImmobile: return "Time immobile (s, summed over robots)";
  }
  return "?";
}

const std::vector<Metric>& all_metrics() {
  static const std::vector<Metric> kAll = {Metric::kCoverage, Metric::kVictims, Metric::kThesisInteractions,
                                           Metric::kInteractions, Metric::kTimeImmobile};
  return kAll;
}

double value(const TrialSample& s, Metric m) {
  switch (m) {
    case Metric::kCoverage: return 100.0 * s.coverage;
    case Metric::kVictims: return s.victims_correct;
    case Metric::kInteractions: return static_cast<double>(s.interactions);
    case Metric::kThesisInteractions: return static_cast<double>(s.thesis_interactions());
    case Metric::kTimeImmobile: return s.time_immobile_s;
  }
  return 0.0;
}

std::string world_file_name(const std::string& world, int robots) {
  return world + "_r" + std::to_string(robots) + ".yaml";
}

std::vector<TrialSpec> plan_trials(const StudyConfig& s, const std::map<double, std::vector<std::string>>& worlds,
                                   const std::string& world_dir) {
  std::vector<TrialSpec> out;
  for (double level : s.coverage_levels) {
    auto it = worlds.find(level);
    if (it == worlds.end()) continue;
    for (std::size_t w = 0; w < it->second.size(); ++w)
      for (int robots : s.robots)
        for (std::uint32_t seed : s.run_seeds)
          for (double noise : s.laser_noise_sd_m)
            for (ControlSystem sys : s.control_systems) {
              TrialSpec t;
              t.level = level;
              t.world = it->second[w];
              t.world_file = (std::filesystem::path(world_dir) / world_file_name(t.world, robots)).string();
              t.system = sys;
              t.robots = robots;
              t.seed = seed;
              t.laser_noise_sd_m = noise;
              char id[160];
              std::snprintf(id, sizeof id, "c%02d_w%zu_%s_r%d_s%u_n%g", static_cast<int>(std::lround(level * 100)),
                            w + 1, name(sys), robots, seed, noise * 1000);
              t.id = id;
              out.push_back(std::move(t));
            }
  }
  return out;
}

std::vector<std::size_t> execution_order(const std::vector<TrialSpec>& plan) {
  std::vector<std::size_t> order(plan.size());
  for (std::size_t i = 0; i < order.size(); ++i) order[i] = i;
  std::stable_sort(order.begin(), order.end(), [&](std::size_t a, std::size_t b) {
    if (plan[a].robots != plan[b].robots) return plan[a].robots > plan[b].robots;
    return plan[a].level > plan[b].level;
  });
  return order;
}

double value_at(const TrialResult& r, Metric m, double t) {
  double v = 0.0;
  for (const auto& s : r.samples) {
    if (s.time_s > t + 1e-6) break;
    v = value(s, m);
  }
  return v;
}

Series aggregate(const std::vector<const TrialResult*>& trials, Metric m, double duration_s, double period_s) {
  Series out;
  for (double t = 0.0; t <= duration_s + 1e-6; t += period_s) {
    std::vector<double> xs;
    for (const TrialResult* r : trials)
      if (r != nullptr && !r->failed && !r->samples.empty()) xs.push_back(value_at(*r, m, t));
    double mean = 0.0, sd = 0.0;
    if (!xs.empty()) mean = std::accumulate(xs.begin(), xs.end(), 0.0) / static_cast<double>(xs.size());
    if (xs.size() > 1) {
      double ss = 0.0;
      for (double x : xs) ss += (x - mean) * (x - mean);
      sd = std::sqrt(ss / static_cast<double>(xs.size() - 1));
    }
    out.time_s.push_back(t);
    out.mean.push_back(mean);
    out.sd.push_back(sd);
    out.n.push_back(static_cast<int>(xs.size()));
  }
  return out;
}

namespace {

struct Stat {
  double mean = 0.0;
  double sd = 0.0;
  int n = 0;
};

Stat final_stat(const std::vector<TrialResult>& results, ControlSystem sys, Metric m, double duration_s,
                const std::function<bool(const TrialResult&)>& in_scope) {
  std::vector<const TrialResult*> group;
  for (const auto& r : results)
    if (r.spec.system == sys && in_scope(r)) group.push_back(&r);
  const Series s = aggregate(group, m, duration_s, duration_s);
  if (s.mean.empty()) return {};
  return {s.mean.back(), s.sd.back(), s.n.back()};
}

std::string fmt(double v) {
  char b[32];
  std::snprintf(b, sizeof b, std::fabs(v) >= 100 ? "%.0f" : "%.1f", v);
  return b;
}

}  // namespace

std::vector<Finding> thesis_findings(const std::vector<TrialResult>& results, const StudyConfig& s) {
  struct Claim {
    const char* text;
    ControlSystem better, worse;
    Metric metric;
    bool higher_is_better;
  };
  const Claim claims[] = {
      {"blending covers more of the environment than autonomy", ControlSystem::kBlending, ControlSystem::kAutonomous,
       Metric::kCoverage, true},
      {"blending identifies more victims correctly than autonomy", ControlSystem::kBlending,
       ControlSystem::kAutonomous, Metric::kVictims, true},
      {"blending spends less time immobile than autonomy", ControlSystem::kBlending, ControlSystem::kAutonomous,
       Metric::kTimeImmobile, false},
      {"blending needs fewer operator interactions than teleoperation", ControlSystem::kBlending,
       ControlSystem::kTeleoperated, Metric::kThesisInteractions, false},
  };
  std::vector<std::pair<std::string, std::function<bool(const TrialResult&)>>> scopes;
  for (double level : s.coverage_levels) {
    char b[32];
    std::snprintf(b, sizeof b, "%g %% worlds", level * 100);
    scopes.emplace_back(b, [level](const TrialResult& r) { return std::fabs(r.spec.level - level) < 1e-9; });
  }
  scopes.emplace_back("all worlds", [](const TrialResult&) { return true; });

  auto has = [&](ControlSystem sys) {
    return std::find(s.control_systems.begin(), s.control_systems.end(), sys) != s.control_systems.end();
  };
  std::vector<Finding> out;
  for (const Claim& c : claims) {
    if (!has(c.better) || !has(c.worse)) continue;
    for (const auto& [scope, in_scope] : scopes) {
      const Stat a = final_stat(results, c.better, c.metric, s.duration_s, in_scope);
      const Stat b = final_stat(results, c.worse, c.metric, s.duration_s, in_scope);
      if (a.n == 0 || b.n == 0) continue;
      Finding f;
      f.claim = c.text;
      f.scope = scope;
      f.tie = std::fabs(a.mean - b.mean) < 0.5;
      f.holds = !f.tie && (c.higher_is_better ? a.mean > b.mean : a.mean < b.mean);
      f.evidence = std::string(name(c.better)) + " " + fmt(a.mean) + " +/- " + fmt(a.sd) + " vs " + name(c.worse) + " " +
                   fmt(b.mean) + " +/- " + fmt(b.sd) + " (" + title(c.metric) + ", at " + fmt(s.duration_s / 60) +
                   " min, n = " + std::to_string(a.n) + " / " + std::to_string(b.n) + ")";
      out.push_back(std::move(f));
    }
  }
  return out;
}

}  // namespace usar::trials
