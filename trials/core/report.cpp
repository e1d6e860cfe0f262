#include "trials/core/report.h"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <map>
#include <set>
#include <sstream>
#include <stdexcept>

#include "trials/core/sample_stats.h"

namespace usar::trials {

namespace {

std::string num(double v, int digits = 3) {
  char b[48];
  std::snprintf(b, sizeof b, "%.*f", digits, v);
  return b;
}

std::vector<std::string> split(const std::string& line, char sep) {
  std::vector<std::string> out;
  std::string cur;
  for (char c : line) {
    if (c == sep) {
      out.push_back(cur);
      cur.clear();
    } else {
      cur += c;
    }
  }
  out.push_back(cur);
  return out;
}

const char* colour(ControlSystem s) {
  switch (s) {
    case ControlSystem::kAutonomous: return "#d62728";
    case ControlSystem::kTeleoperated: return "#1f77b4";
    case ControlSystem::kBlending: return "#2ca02c";
  }
  return "#000";
}

std::string level_name(double level) {
  char b[32];
  std::snprintf(b, sizeof b, "%g %%", level * 100);
  return b;
}

/// A round upper bound for a chart's axis: 1, 2 or 5 times a power of ten, at least `v`.
double round_top(double v) {
  const double mag = std::pow(10.0, std::floor(std::log10(v)));
  for (double f : {1.0, 2.0, 5.0})
    if (f * mag >= v - 1e-9) return f * mag;
  return 10.0 * mag;
}

std::vector<const TrialResult*> group(const std::vector<TrialResult>& results, double level, ControlSystem sys) {
  std::vector<const TrialResult*> g;
  for (const auto& r : results)
    if (std::fabs(r.spec.level - level) < 1e-9 && r.spec.system == sys) g.push_back(&r);
  return g;
}

}  // namespace

std::string trial_csv(const TrialResult& r) {
  std::set<std::string> kinds;
  for (const auto& s : r.samples)
    for (const auto& [k, v] : s.interactions_by_kind) kinds.insert(k);
  std::ostringstream o;
  o << "# trial=" << r.spec.id << " world=" << r.spec.world << " level=" << r.spec.level
    << " system=" << name(r.spec.system) << " robots=" << r.spec.robots << " seed=" << r.spec.seed
    << " laser_noise_sd_m=" << r.spec.laser_noise_sd_m << " halted_on_coverage=" << (r.halted_on_coverage ? 1 : 0)
    << " failed=" << (r.failed ? 1 : 0) << " wall_s=" << num(r.wall_s, 1) << " sim_s=" << num(r.sim_s, 1)
    << " lockstep_timeouts=" << r.lockstep_timeouts << " operator_commands=" << r.operator_commands
    << " truth_ticks_incomplete=" << r.truth_ticks_incomplete << " free_area_m2=" << num(r.free_area_m2, 2);
  if (r.spec.system != ControlSystem::kAutonomous) {
    const OperatorActivity& a = r.operator_activity;
    o << " stuck_answered=" << a.stuck_answered << " confused_answered=" << a.confused_answered
      << " guidance_routes=" << a.guidance_routes << " tuning_commands=" << a.tuning_commands
      << " replans=" << a.replans << " routes=" << a.routes << " stuck_alerts_seen=" << a.stuck_alerts_seen
      << " freed=" << a.freed << " median_free_s=" << num(a.median_free_s, 1);
    const OperatorLoadSummary& l = a.load;
    o << " help_alerts=" << l.help_alerts << " alerts_answered=" << l.answered << " alerts_cleared_first="
      << l.cleared_first << " alerts_open_at_end=" << l.open_at_end << " alert_wait_median_s="
      << num(l.wait_median_s, 1) << " alert_wait_p90_s=" << num(l.wait_p90_s, 1) << " neglect_mean_s="
      << num(l.neglect_mean_s, 1) << " neglect_max_s=" << num(l.neglect_max_s, 1);
  }
  o << "\n";
  if (r.failed) o << "# failure: " << r.failure << "\n";
  o << "time_s,coverage,victims_correct,real_correct,negative_correct,misclassified,time_immobile_s,interactions,"
       "thesis_interactions";
  for (const auto& k : kinds) o << ",kind:" << k;
  o << "\n";
  for (const auto& s : r.samples) {
    o << num(s.time_s, 1) << "," << num(s.coverage, 5) << "," << s.victims_correct << "," << s.real_correct << ","
      << s.negative_correct << "," << s.misclassified << "," << num(s.time_immobile_s, 1) << "," << s.interactions
      << "," << s.thesis_interactions();
    for (const auto& k : kinds) {
      auto it = s.interactions_by_kind.find(k);
      o << "," << (it == s.interactions_by_kind.end() ? 0 : it->second);
    }
    o << "\n";
  }
  return o.str();
}

TrialResult parse_trial_csv(const std::string& text, const std::string& origin) {
  TrialResult r;
  std::istringstream in(text);
  std::string line;
  std::vector<std::string> header;
  int line_no = 0;
  while (std::getline(in, line)) {
    ++line_no;
    if (line.empty()) continue;
    if (line[0] == '#') {
      if (line.rfind("# failure: ", 0) == 0) r.failure = line.substr(11);
      for (const auto& field : split(line.substr(1), ' ')) {
        const auto eq = field.find('=');
        if (eq == std::string::npos) continue;
        const std::string k = field.substr(0, eq), v = field.substr(eq + 1);
        if (k == "trial") r.spec.id = v;
        else if (k == "world") r.spec.world = v;
        else if (k == "level") r.spec.level = std::stod(v);
        else if (k == "system") r.spec.system = v == "autonomous" ? ControlSystem::kAutonomous
                                               : v == "teleoperated" ? ControlSystem::kTeleoperated
                                                                     : ControlSystem::kBlending;
        else if (k == "robots") r.spec.robots = std::stoi(v);
        else if (k == "seed") r.spec.seed = static_cast<std::uint32_t>(std::stoul(v));
        else if (k == "laser_noise_sd_m") r.spec.laser_noise_sd_m = std::stod(v);
        else if (k == "halted_on_coverage") r.halted_on_coverage = v == "1";
        else if (k == "failed") r.failed = v == "1";
        else if (k == "wall_s") r.wall_s = std::stod(v);
        else if (k == "sim_s") r.sim_s = std::stod(v);
        else if (k == "lockstep_timeouts") r.lockstep_timeouts = std::stoull(v);
        else if (k == "operator_commands") r.operator_commands = std::stoull(v);
        else if (k == "truth_ticks_incomplete") r.truth_ticks_incomplete = std::stoull(v);
        else if (k == "stuck_answered") r.operator_activity.stuck_answered = std::stoull(v);
        else if (k == "confused_answered") r.operator_activity.confused_answered = std::stoull(v);
        else if (k == "guidance_routes") r.operator_activity.guidance_routes = std::stoull(v);
        else if (k == "tuning_commands") r.operator_activity.tuning_commands = std::stoull(v);
        else if (k == "replans") r.operator_activity.replans = std::stoull(v);
        else if (k == "routes") r.operator_activity.routes = std::stoull(v);
        else if (k == "stuck_alerts_seen") r.operator_activity.stuck_alerts_seen = std::stoull(v);
        else if (k == "freed") r.operator_activity.freed = std::stoull(v);
        else if (k == "median_free_s") r.operator_activity.median_free_s = std::stod(v);
        else if (k == "help_alerts") r.operator_activity.load.help_alerts = std::stoull(v);
        else if (k == "alerts_answered") r.operator_activity.load.answered = std::stoull(v);
        else if (k == "alerts_cleared_first") r.operator_activity.load.cleared_first = std::stoull(v);
        else if (k == "alerts_open_at_end") r.operator_activity.load.open_at_end = std::stoull(v);
        else if (k == "alert_wait_median_s") r.operator_activity.load.wait_median_s = std::stod(v);
        else if (k == "alert_wait_p90_s") r.operator_activity.load.wait_p90_s = std::stod(v);
        else if (k == "neglect_mean_s") r.operator_activity.load.neglect_mean_s = std::stod(v);
        else if (k == "neglect_max_s") r.operator_activity.load.neglect_max_s = std::stod(v);
        else if (k == "free_area_m2") r.free_area_m2 = std::stod(v);
      }
      continue;
    }
    const auto cols = split(line, ',');
    if (header.empty()) {
      header = cols;
      if (header.size() < 9 || header[0] != "time_s")
        throw std::runtime_error(origin + ":" + std::to_string(line_no) + ": not a trial CSV header");
      continue;
    }
    if (cols.size() != header.size())
      throw std::runtime_error(origin + ":" + std::to_string(line_no) + ": expected " + std::to_string(header.size()) +
                               " columns, found " + std::to_string(cols.size()));
    TrialSample s;
    s.time_s = std::stod(cols[0]);
    s.coverage = std::stod(cols[1]);
    s.victims_correct = std::stoi(cols[2]);
    s.real_correct = std::stoi(cols[3]);
    s.negative_correct = std::stoi(cols[4]);
    s.misclassified = std::stoi(cols[5]);
    s.time_immobile_s = std::stod(cols[6]);
    s.interactions = std::stoull(cols[7]);
    for (std::size_t i = 9; i < cols.size(); ++i)
      if (header[i].rfind("kind:", 0) == 0) s.interactions_by_kind[header[i].substr(5)] = std::stoull(cols[i]);
    r.samples.push_back(std::move(s));
  }
  if (header.empty()) throw std::runtime_error(origin + ": no CSV header");
  return r;
}

std::string tables_markdown(const std::vector<TrialResult>& results, const StudyConfig& s) {
  std::ostringstream o;
  o << "# Results tables (" << s.name << ")\n\n"
    << "Mean and standard deviation over the worlds of each coverage level, every "
    << num(s.sample_period_s, 0) << " s of sim time (laid out like the thesis's Appendix A). Trials that halted "
    << "early on coverage keep their final values.\n";
  for (double level : s.coverage_levels) {
    for (Metric m : all_metrics()) {
      o << "\n## " << title(m) << ", " << level_name(level) << " obstacle coverage\n\n| min |";
      std::vector<Series> cols;
      for (ControlSystem sys : s.control_systems) {
        o << " " << name(sys) << " mean | sd |";
        cols.push_back(aggregate(group(results, level, sys), m, s.duration_s, s.sample_period_s));
      }
      o << "\n|---:|";
      for (std::size_t i = 0; i < cols.size(); ++i) o << "---:|---:|";
      o << "\n";
      if (cols.empty()) continue;
      for (std::size_t k = 0; k < cols[0].time_s.size(); ++k) {
        o << "| " << num(cols[0].time_s[k] / 60.0, 0) << " |";
        for (const auto& c : cols) o << " " << num(c.mean[k], 1) << " | " << num(c.sd[k], 1) << " |";
        o << "\n";
      }
    }
  }
  return o.str();
}

std::string plot_svg(const std::vector<TrialResult>& results, const StudyConfig& s, double level, Metric m) {
  const double W = 640, H = 400, L = 70, R = 150, T = 40, B = 50;
  std::vector<std::pair<ControlSystem, Series>> lines;
  double ymax = m == Metric::kCoverage ? 100.0 : 1.0;
  for (ControlSystem sys : s.control_systems) {
    Series ser = aggregate(group(results, level, sys), m, s.duration_s, s.sample_period_s);
    for (std::size_t k = 0; k < ser.mean.size(); ++k) ymax = std::max(ymax, ser.mean[k] + ser.sd[k]);
    lines.emplace_back(sys, std::move(ser));
  }
  const double top = round_top(ymax);
  const double tmax = s.duration_s / 60.0;
  auto X = [&](double t_min) { return L + (W - L - R) * t_min / tmax; };
  auto Y = [&](double v) { return H - B - (H - T - B) * std::clamp(v / top, 0.0, 1.0); };
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' viewBox='0 0 " << W << " " << H
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n";
  o << "<text x='" << L << "' y='22' font-size='14'>" << title(m) << " - " << level_name(level)
    << " obstacle coverage</text>\n";
  for (int i = 0; i <= 5; ++i) {
    const double v = top * i / 5.0, y = Y(v);
    o << "<line x1='" << L << "' y1='" << y << "' x2='" << W - R << "' y2='" << y << "' stroke='#ddd'/>";
    o << "<text x='" << L - 6 << "' y='" << y + 4 << "' text-anchor='end'>" << num(v, v == std::floor(v) ? 0 : 1)
      << "</text>\n";
  }
  const int xticks = 6;
  for (int i = 0; i <= xticks; ++i) {
    const double t = tmax * i / xticks;
    o << "<text x='" << X(t) << "' y='" << H - B + 18 << "' text-anchor='middle'>" << num(t, 0) << "</text>\n";
  }
  o << "<text x='" << (L + W - R) / 2 << "' y='" << H - 12 << "' text-anchor='middle'>time (min of sim time)</text>\n";
  o << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
    << "' fill='none' stroke='#333'/>\n";
  int legend = 0;
  for (const auto& [sys, ser] : lines) {
    if (ser.mean.empty() || ser.n.empty() || ser.n[0] == 0) continue;
    std::ostringstream band_up, band_down, line;
    for (std::size_t k = 0; k < ser.mean.size(); ++k) {
      const double t = ser.time_s[k] / 60.0;
      band_up << (k ? " L" : "M") << X(t) << "," << Y(ser.mean[k] + ser.sd[k]);
      line << (k ? " L" : "M") << X(t) << "," << Y(ser.mean[k]);
    }
    for (std::size_t k = ser.mean.size(); k-- > 0;)
      band_down << " L" << X(ser.time_s[k] / 60.0) << "," << Y(ser.mean[k] - ser.sd[k]);
    o << "<path d='" << band_up.str() << band_down.str() << " Z' fill='" << colour(sys)
      << "' fill-opacity='0.12' stroke='none'/>\n";
    o << "<path d='" << line.str() << "' fill='none' stroke='" << colour(sys) << "' stroke-width='2'/>\n";
    const double ly = T + 16 + 20 * legend++;
    o << "<line x1='" << W - R + 12 << "' y1='" << ly - 4 << "' x2='" << W - R + 36 << "' y2='" << ly - 4
      << "' stroke='" << colour(sys) << "' stroke-width='3'/><text x='" << W - R + 42 << "' y='" << ly << "'>"
      << name(sys) << " (n=" << ser.n[0] << ")</text>\n";
  }
  o << "</svg>\n";
  return o.str();
}

std::string report_markdown(const std::vector<TrialResult>& results, const StudyConfig& s, const RunInfo& info) {
  int failed = 0, halted = 0;
  double sim = 0.0;
  std::uint64_t timeouts = 0;
  for (const auto& r : results) {
    failed += r.failed ? 1 : 0;
    halted += r.halted_on_coverage ? 1 : 0;
    sim += r.sim_s;
    timeouts += r.lockstep_timeouts;
  }
  std::ostringstream o;
  o << "# Trials report: " << s.name << "\n\n";
  if (!s.description.empty()) o << s.description << "\n\n";
  o << "- Command: `" << info.command << "`\n"
    << "- Trials: " << results.size() << " (" << failed << " failed, " << halted
    << " halted early on coverage), " << info.parallel << " in parallel\n"
    << "- Wall time: " << num(info.wall_s, 0) << " s for " << num(sim / 60.0, 1) << " min of sim time ("
    << num(info.wall_s > 0 ? sim / info.wall_s : 0.0, 1) << "x real time overall); lockstep timeouts: " << timeouts
    << "\n"
    << "- Worlds: " << s.worlds_per_level << " per coverage level, chosen from " << s.candidates_per_level
    << " generated (thesis 5.3.3); fleet sizes:";
  for (int r : s.robots) o << " " << r;
  o << "; " << s.real_victims << " real and " << s.negative_victims << " negative victims";
  if (s.arena_scales_with_robots)
    o << " at " << s.robots.front() << " robots; the arena's area, victims and voids grow in proportion to the fleet";
  o << "\n"
    << "- Each trial: up to " << num(s.duration_s / 60.0, 0) << " min of sim time, halting at "
    << num(100 * s.halt_coverage_low, 0) << " % coverage on 5 % worlds and " << num(100 * s.halt_coverage, 0)
    << " % on the others\n\n";
  o << "## The thesis's findings, checked against these data\n\n"
       "Each claim compares two control systems on the same worlds (one pair per world), on the trials' final "
       "values, with a one-sided exact Wilcoxon signed-rank test in the thesis's direction; it holds only at p < 0.05, "
       "otherwise it is not shown (with 5 worlds, p < 0.05 needs all 5 pairs in the thesis's direction). r is the "
       "matched-pairs rank-biserial correlation (1: every world in the thesis's direction, -1: every world against "
       "it). Standard deviations are over worlds.\n\n"
       "| claim | scope | holds | pairs | p | r | evidence |\n|---|---|---|---:|---:|---:|---|\n";
  for (const auto& f : thesis_findings(results, s))
    o << "| " << f.claim << " | " << f.scope << " | " << (f.holds ? "yes" : "not shown") << " | " << f.pairs << " | "
      << p_text(f.p) << " | " << num(f.effect, 2) << " | " << f.evidence << " |\n";
  if (const auto checks = thesis_shape_checks(results, s); !checks.empty()) {
    o << "\n## The shape of the thesis's results\n\n| check | met | measured (means over worlds) |\n|---|---|---|\n";
    for (const auto& c : checks) o << "| " << c.check << " | " << (c.met ? "yes" : "**no**") << " | " << c.measured << " |\n";
  }
  if (!info.plots.empty()) {
    o << "\n## Plots\n\n";
    for (const auto& p : info.plots) o << "![" << p << "](" << p << ")\n";
  }
  o << "\n" << mechanism_markdown(results, s) << "\n" << thesis_comparison_markdown(results, s);
  if (s.robots.size() > 1) o << "\n" << fleet_table_markdown(results, s);
  if (s.run_seeds.size() > 1 || s.laser_noise_sd_m.size() > 1) o << "\n" << robustness_markdown(results, s);
  if (failed > 0) {
    o << "\n## Failed trials\n\n";
    for (const auto& r : results)
      if (r.failed) o << "- " << r.spec.id << ": " << r.failure << "\n";
  }
  o << "\nFull tables: [tables.md](tables.md); one CSV per trial in `trials/`.\n";
  return o.str();
}

std::string immobile_by_level_svg(const std::vector<TrialResult>& results, const StudyConfig& s) {
  const double W = 640, H = 400, L = 70, R = 150, T = 40, B = 50;
  struct Bar {
    double level;
    ControlSystem sys;
    double mean, sd;
  };
  std::vector<Bar> bars;
  double top = 1.0;
  for (double level : s.coverage_levels)
    for (ControlSystem sys : s.control_systems) {
      const Series ser = aggregate(group(results, level, sys), Metric::kTimeImmobile, s.duration_s, s.duration_s);
      if (ser.n.empty() || ser.n.back() == 0) continue;
      bars.push_back({level, sys, ser.mean.back(), ser.sd.back()});
      top = std::max(top, ser.mean.back() + ser.sd.back());
    }
  const double ymax = round_top(top);
  auto Y = [&](double v) { return H - B - (H - T - B) * std::clamp(v / ymax, 0.0, 1.0); };
  const double group_w = (W - L - R) / std::max<std::size_t>(1, s.coverage_levels.size());
  const double bar_w = group_w * 0.8 / std::max<std::size_t>(1, s.control_systems.size());
  std::ostringstream o;
  o << "<svg xmlns='http://www.w3.org/2000/svg' width='" << W << "' height='" << H << "' viewBox='0 0 " << W << " " << H
    << "' font-family='sans-serif' font-size='12'>\n<rect width='100%' height='100%' fill='white'/>\n"
    << "<text x='" << L << "' y='22' font-size='14'>Time immobile at the end of the trials (s, summed over robots)</text>\n";
  for (int i = 0; i <= 5; ++i) {
    const double v = ymax * i / 5.0, y = Y(v);
    o << "<line x1='" << L << "' y1='" << y << "' x2='" << W - R << "' y2='" << y << "' stroke='#ddd'/><text x='" << L - 6
      << "' y='" << y + 4 << "' text-anchor='end'>" << num(v, 0) << "</text>\n";
  }
  for (std::size_t li = 0; li < s.coverage_levels.size(); ++li)
    o << "<text x='" << L + group_w * (li + 0.5) << "' y='" << H - B + 18 << "' text-anchor='middle'>"
      << level_name(s.coverage_levels[li]) << "</text>\n";
  o << "<text x='" << (L + W - R) / 2 << "' y='" << H - 12 << "' text-anchor='middle'>obstacle coverage</text>\n";
  for (const Bar& b : bars) {
    const auto li = static_cast<std::size_t>(
        std::find_if(s.coverage_levels.begin(), s.coverage_levels.end(), [&](double l) { return std::fabs(l - b.level) < 1e-9; }) -
        s.coverage_levels.begin());
    const auto si = static_cast<std::size_t>(std::find(s.control_systems.begin(), s.control_systems.end(), b.sys) -
                                             s.control_systems.begin());
    const double x = L + group_w * li + group_w * 0.1 + bar_w * si;
    o << "<rect x='" << x << "' y='" << Y(b.mean) << "' width='" << bar_w * 0.9 << "' height='" << Y(0) - Y(b.mean)
      << "' fill='" << colour(b.sys) << "'/><line x1='" << x + bar_w * 0.45 << "' y1='" << Y(b.mean + b.sd) << "' x2='"
      << x + bar_w * 0.45 << "' y2='" << Y(std::max(0.0, b.mean - b.sd)) << "' stroke='#333'/>\n";
  }
  int legend = 0;
  for (ControlSystem sys : s.control_systems) {
    const double ly = T + 16 + 20 * legend++;
    o << "<rect x='" << W - R + 12 << "' y='" << ly - 10 << "' width='24' height='10' fill='" << colour(sys)
      << "'/><text x='" << W - R + 42 << "' y='" << ly << "'>" << name(sys) << "</text>\n";
  }
  o << "<rect x='" << L << "' y='" << T << "' width='" << W - L - R << "' height='" << H - T - B
    << "' fill='none' stroke='#333'/>\n</svg>\n";
  return o.str();
}

std::string mechanism_markdown(const std::vector<TrialResult>& results, const StudyConfig& s) {
  std::ostringstream o;
  o << "## The mechanism: what the operator did\n\n"
       "Means over the worlds of each level, per trial. Stuck alerts answered: escapes (blending: take the robot over, "
       "back it out with the joystick, route it clear, hand it back; teleoperation: the same without the mode change). "
       "Guidance: blending routes to unsearched space without an alert. Tuning: blending behaviour parameters changed "
       "(5.4). Routes and replans: teleoperation. Commands by kind: the bridge's counts at the end.\n\n"
       "Stuck alerts seen, and freed: the robot moved 0.3 m from where its alert found it; the median time from seeing "
       "the alert to that (per trial, then the mean over worlds).\n\n"
       "| system | level | stuck alerts seen | freed | median time to free (s) | stuck answered | confused answered | "
       "guidance routes | tuning commands | routes | replans | commands by kind |\n"
       "|---|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---|\n";
  for (ControlSystem sys : s.control_systems) {
    if (sys == ControlSystem::kAutonomous) continue;
    for (double level : s.coverage_levels) {
      const auto g = group(results, level, sys);
      double n = 0;
      OperatorActivity sum;
      double free_s = 0, free_n = 0;
      std::map<std::string, double> kinds;
      for (const TrialResult* r : g) {
        if (r->failed || r->samples.empty()) continue;
        ++n;
        const OperatorActivity& a = r->operator_activity;
        sum.stuck_answered += a.stuck_answered;
        sum.confused_answered += a.confused_answered;
        sum.guidance_routes += a.guidance_routes;
        sum.tuning_commands += a.tuning_commands;
        sum.routes += a.routes;
        sum.replans += a.replans;
        sum.stuck_alerts_seen += a.stuck_alerts_seen;
        sum.freed += a.freed;
        if (a.freed > 0) {
          free_s += a.median_free_s;
          ++free_n;
        }
        for (const auto& [k, v] : r->samples.back().interactions_by_kind) kinds[k] += static_cast<double>(v);
      }
      if (n == 0) continue;
      auto m = [&](std::uint64_t v) { return num(static_cast<double>(v) / n, 1); };
      o << "| " << name(sys) << " | " << level_name(level) << " | " << m(sum.stuck_alerts_seen) << " | " << m(sum.freed)
        << " | " << (free_n > 0 ? num(free_s / free_n, 1) : std::string("-")) << " | " << m(sum.stuck_answered) << " | "
        << m(sum.confused_answered) << " | " << m(sum.guidance_routes) << " | " << m(sum.tuning_commands) << " | "
        << m(sum.routes) << " | " << m(sum.replans) << " | ";
      bool first = true;
      for (const auto& [k, v] : kinds) {
        o << (first ? "" : ", ") << k << " " << num(v / n, 1);
        first = false;
      }
      o << " |\n";
    }
  }
  return o.str();
}

namespace {

/// What the thesis's text (5.6-5.7) says of a system's final value at a level;
/// empty when only its figures give it.
std::string thesis_says(ControlSystem sys, double level, Metric m) {
  const int l = static_cast<int>(std::lround(level * 100));
  using CS = ControlSystem;
  switch (m) {
    case Metric::kCoverage:
      if (sys == CS::kTeleoperated && l <= 15) return "80-85 (target reached)";
      if (sys == CS::kAutonomous && l == 5) return "85 (target reached)";
      if (sys == CS::kBlending && l <= 10) return l == 5 ? "85 (target, often within 15 min)" : "80 (target, often within 15 min)";
      return "";
    case Metric::kVictims:
      if (sys == CS::kTeleoperated && l >= 15) return "15 (all)";
      if (sys == CS::kAutonomous && l <= 10) return "14 (all but one)";
      if (sys == CS::kBlending && l <= 10) return "15 (before 15 min)";
      return "";
    case Metric::kTimeImmobile:
      if (sys == CS::kBlending && l <= 10) return "negligible";
      if (sys == CS::kBlending && l == 20) return "> 2,000";
      if (sys == CS::kAutonomous && l == 20) return "~3,000 (blending's is a third less)";
      return "";
    case Metric::kThesisInteractions:
      if (sys == CS::kTeleoperated) return l == 5 ? "~10 / min" : l == 20 ? "~14 / min" : "~12 / min";
      if (sys == CS::kBlending && l <= 10) return "< 50 (in 15 min)";
      if (sys == CS::kBlending && l == 15) return "just under 150";
      if (sys == CS::kBlending && l == 20) return "~2x the 15 % value (~9.5 / min)";
      return "";
    case Metric::kInteractions: return "";
  }
  return "";
}

}  // namespace

std::string thesis_comparison_markdown(const std::vector<TrialResult>& results, const StudyConfig& s) {
  std::ostringstream o;
  o << "## Our means beside the thesis's\n\n"
       "Final values (at the end of the trials, halted trials keeping their last values), mean +/- sd over worlds. "
       "The thesis column quotes its text (5.6-5.7); \"figure only\" means the thesis gives the value only in a figure, "
       "which the text we have does not include. The teleoperated/blending interaction ratio the thesis gives is 5, "
       "4.8, 2.5 and 1.5 at 5, 10, 15 and 20 %.\n\n"
       "| metric | level | system | ours | thesis |\n|---|---|---|---:|---|\n";
  for (Metric m : {Metric::kCoverage, Metric::kVictims, Metric::kTimeImmobile, Metric::kThesisInteractions})
    for (double level : s.coverage_levels)
      for (ControlSystem sys : s.control_systems) {
        const Series ser = aggregate(group(results, level, sys), m, s.duration_s, s.duration_s);
        if (ser.n.empty() || ser.n.back() == 0) continue;
        std::string t = thesis_says(sys, level, m);
        if (m == Metric::kThesisInteractions && sys == ControlSystem::kAutonomous) t = "0";
        o << "| " << title(m) << " | " << level_name(level) << " | " << name(sys) << " | " << num(ser.mean.back(), 1)
          << " +/- " << num(ser.sd.back(), 1) << " | " << (t.empty() ? "figure only" : t) << " |\n";
      }
  return o.str();
}

std::string fleet_table_markdown(const std::vector<TrialResult>& results, const StudyConfig& s) {
  std::ostringstream o;
  o << "## Fleet size (one simulated operator)\n\n"
       "Means over the worlds of each fleet size, at the end of the trials. Coverage per robot: the covered "
       "free area divided by the robots. Help alerts: stuck and confused alerts the operator saw (answered and cleared first: "
       "shares of all of them, pooled over the worlds); an alert "
       "waits from its raise to the operator's first command to its robot (joystick, waypoints, behaviour, "
       "mode, stop), or to the first look at which it had cleared; alerts still waiting at the end are "
       "counted, not timed. Neglect: the stretches a robot ran without a command (commands less than 1 s "
       "apart are one interaction), from the trial's start to its end.\n\n"
       "| robots | system | arena free (m^2) | coverage at end (%) | coverage per robot (m^2) | interactions | "
       "interactions per robot | thesis interactions per robot | help alerts per robot | answered (%) | "
       "cleared first (%) | waiting at end | alert wait median (s) | alert wait p90 (s) | neglect mean (s) | "
       "neglect max (s) | victims correct | time immobile per robot (s) | n |\n"
       "|---:|---|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|---:|\n";
  for (int robots : s.robots)
    for (ControlSystem sys : s.control_systems) {
      std::vector<const TrialResult*> g;
      for (const auto& r : results)
        if (r.spec.robots == robots && r.spec.system == sys) g.push_back(&r);
      if (g.empty()) continue;
      auto fin = [&](Metric m) { return aggregate(g, m, s.duration_s, s.duration_s).mean.back(); };
      const int n = aggregate(g, Metric::kCoverage, s.duration_s, s.duration_s).n.back();
      std::vector<double> free_m2, per_robot_m2, help, open, wait_med, wait_p90, neglect, neglect_max;
      double seen = 0.0, answered = 0.0, cleared = 0.0;  // pooled over the trials
      for (const TrialResult* r : g) {
        if (r->failed || r->samples.empty()) continue;
        const OperatorLoadSummary& l = r->operator_activity.load;
        free_m2.push_back(r->free_area_m2);
        per_robot_m2.push_back(r->samples.back().coverage * r->free_area_m2 / robots);
        help.push_back(static_cast<double>(l.help_alerts) / robots);
        seen += static_cast<double>(l.help_alerts);
        answered += static_cast<double>(l.answered);
        cleared += static_cast<double>(l.cleared_first);
        open.push_back(static_cast<double>(l.open_at_end));
        wait_med.push_back(l.wait_median_s);
        wait_p90.push_back(l.wait_p90_s);
        neglect.push_back(l.neglect_mean_s);
        neglect_max.push_back(l.neglect_max_s);
      }
      auto m = [](const std::vector<double>& xs, int digits) { return num(mean_sd(xs).mean, digits); };
      auto share = [&](double k) { return seen > 0 ? num(100.0 * k / seen, 0) : std::string("-"); };
      o << "| " << robots << " | " << name(sys) << " | " << m(free_m2, 0) << " | " << num(fin(Metric::kCoverage), 1)
        << " | " << m(per_robot_m2, 1) << " | " << num(fin(Metric::kInteractions), 1) << " | "
        << num(fin(Metric::kInteractions) / robots, 2) << " | " << num(fin(Metric::kThesisInteractions) / robots, 2)
        << " | " << m(help, 2) << " | " << share(answered) << " | " << share(cleared) << " | " << m(open, 1) << " | "
        << m(wait_med, 1) << " | " << m(wait_p90, 1) << " | " << m(neglect, 1) << " | " << m(neglect_max, 0) << " | "
        << num(fin(Metric::kVictims), 1) << " | " << num(fin(Metric::kTimeImmobile) / robots, 1) << " | " << n
        << " |\n";
    }
  return o.str();
}

std::string robustness_markdown(const std::vector<TrialResult>& results, const StudyConfig& s) {
  std::ostringstream o;
  o << "## Robustness: do the orderings survive other seeds and laser noise?\n\n"
       "| seed | laser noise sd (m) | claim | scope | holds | evidence |\n|---:|---:|---|---|---|---|\n";
  for (std::uint32_t seed : s.run_seeds)
    for (double noise : s.laser_noise_sd_m) {
      std::vector<TrialResult> subset;
      for (const auto& r : results)
        if (r.spec.seed == seed && std::fabs(r.spec.laser_noise_sd_m - noise) < 1e-12) subset.push_back(r);
      for (const auto& f : thesis_findings(subset, s))
        if (f.scope == "all worlds")
          o << "| " << seed << " | " << noise << " | " << f.claim << " | " << f.scope << " | " << verdict(f) << " | "
            << f.evidence << " |\n";
    }
  return o.str();
}

}  // namespace usar::trials
