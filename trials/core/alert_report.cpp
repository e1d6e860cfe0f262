#include "trials/core/alert_report.h"

#include <cstdio>
#include <sstream>

namespace usar::trials {

namespace {

std::string secs(SimTime t) {
  char b[32];
  std::snprintf(b, sizeof b, "%.1f", t.seconds());
  return b;
}

}  // namespace

std::string alert_report_header(const std::string& kind, SimTime observed, std::size_t robots, bool random_driver) {
  std::ostringstream o;
  o << "alert score (" << kind << ") over " << secs(observed) << " s of sim time, " << robots << " robot(s)"
    << (random_driver ? ", random driver" : "") << "\n";
  return o.str();
}

std::string alert_report(const std::string& recogniser, const Score& s, const ScoreConfig& sc) {
  std::ostringstream o;
  char line[512];
  std::snprintf(line, sizeof line,
                "%s: wedged episodes >= 1 s: %d, detected %d (recall %.3f; %d within 2 s; latency median %.1f s, "
                "max %.1f s); alerts %zu, true %d (precision %.3f)",
                recogniser.c_str(), s.counted_episodes, s.detected_episodes, s.recall, s.timely_episodes,
                s.median_latency_s, s.max_latency_s, s.alerts.size(), s.true_alerts, s.precision);
  o << line << "\n";
  for (const auto& e : s.episodes) {
    if (e.counted && !e.detected)
      o << "  missed: " << e.robot_id << " wedged " << secs(e.start) << " .. " << secs(e.end) << " s\n";
    if (e.counted && e.detected && e.latency_s > sc.timely_s)
      o << "  late: " << e.robot_id << " wedged " << secs(e.start) << " .. " << secs(e.end) << " s, alert #"
        << e.alert_id << " after " << e.latency_s << " s\n";
  }
  for (const auto& a : s.alerts)
    if (!a.true_positive)
      o << "  false alarm: #" << a.alert.id << " " << a.alert.robot_id << " raised at " << secs(a.alert.raised)
        << " s\n";
  o << "SCORE recogniser=" << recogniser << " episodes=" << s.counted_episodes << " detected=" << s.detected_episodes
    << " timely=" << s.timely_episodes << " alerts=" << s.alerts.size() << " true=" << s.true_alerts << "\n";
  return o.str();
}

}  // namespace usar::trials
