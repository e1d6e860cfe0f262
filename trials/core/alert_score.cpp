#include "trials/core/alert_score.h"

#include <algorithm>

namespace usar::trials {

std::vector<Episode> wedged_episodes(const std::string& robot_id, const std::vector<TruthSample>& series,
                                     double tick_period_s, const ScoreConfig& cfg) {
  std::vector<Episode> out;
  const SimTime tick = SimTime::from_seconds(tick_period_s);
  const SimTime merge = SimTime::from_seconds(cfg.merge_gap_s);
  for (const TruthSample& s : series) {
    if (!s.wedged) continue;
    if (!out.empty() && s.stamp - out.back().end <= merge) {
      out.back().end = s.stamp + tick;
      continue;
    }
    Episode e;
    e.robot_id = robot_id;
    e.start = s.stamp;
    e.end = s.stamp + tick;
    out.push_back(e);
  }
  for (Episode& e : out) e.counted = (e.end - e.start).seconds() >= cfg.min_episode_s && e.start.seconds() >= cfg.from_s;
  return out;
}

Score score_alerts(const std::map<std::string, std::vector<TruthSample>>& truth, const std::vector<AlertSpan>& alerts,
                   double tick_period_s, const ScoreConfig& cfg) {
  Score s;
  const SimTime slack = SimTime::from_seconds(cfg.slack_s);
  for (const auto& [robot, series] : truth)
    for (Episode& e : wedged_episodes(robot, series, tick_period_s, cfg)) s.episodes.push_back(e);
  std::vector<double> latencies;
  for (Episode& e : s.episodes) {
    for (const AlertSpan& a : alerts) {
      if (a.robot_id != e.robot_id) continue;
      // Matches if it was raised near the episode or was open during it.
      const SimTime until = a.resolved ? *a.resolved : SimTime{INT64_MAX};
      const bool near = a.raised >= e.start - slack && a.raised <= e.end + slack;
      const bool open_during = a.raised <= e.start && until >= e.start;
      if (!near && !open_during) continue;
      const double latency = std::max(0.0, (a.raised - e.start).seconds());
      if (!e.detected || latency < e.latency_s) {
        e.detected = true;
        e.latency_s = latency;
        e.alert_id = a.id;
      }
    }
    if (!e.counted) continue;
    ++s.counted_episodes;
    if (!e.detected) continue;
    ++s.detected_episodes;
    latencies.push_back(e.latency_s);
    if (e.latency_s <= cfg.timely_s) ++s.timely_episodes;
  }
  for (const AlertSpan& a : alerts) {
    if (a.raised.seconds() < cfg.from_s) continue;
    AlertVerdict v{a, false};
    for (const Episode& e : s.episodes) {
      if (e.robot_id != a.robot_id) continue;
      if (a.raised >= e.start - slack && a.raised <= e.end + slack) {
        v.true_positive = true;
        break;
      }
    }
    s.true_alerts += v.true_positive ? 1 : 0;
    s.alerts.push_back(std::move(v));
  }
  s.recall = s.counted_episodes == 0 ? 1.0 : static_cast<double>(s.detected_episodes) / s.counted_episodes;
  s.precision = s.alerts.empty() ? 1.0 : static_cast<double>(s.true_alerts) / static_cast<double>(s.alerts.size());
  if (!latencies.empty()) {
    std::sort(latencies.begin(), latencies.end());
    s.median_latency_s = latencies[latencies.size() / 2];
    s.max_latency_s = latencies.back();
  }
  return s;
}

Score combine(const Score& a, const Score& b) {
  Score s = a;
  s.episodes.insert(s.episodes.end(), b.episodes.begin(), b.episodes.end());
  s.alerts.insert(s.alerts.end(), b.alerts.begin(), b.alerts.end());
  s.counted_episodes += b.counted_episodes;
  s.detected_episodes += b.detected_episodes;
  s.timely_episodes += b.timely_episodes;
  s.true_alerts += b.true_alerts;
  s.recall = s.counted_episodes == 0 ? 1.0 : static_cast<double>(s.detected_episodes) / s.counted_episodes;
  s.precision = s.alerts.empty() ? 1.0 : static_cast<double>(s.true_alerts) / static_cast<double>(s.alerts.size());
  std::vector<double> lat;
  for (const Episode& e : s.episodes)
    if (e.counted && e.detected) lat.push_back(e.latency_s);
  std::sort(lat.begin(), lat.end());
  s.median_latency_s = lat.empty() ? 0.0 : lat[lat.size() / 2];
  s.max_latency_s = lat.empty() ? 0.0 : lat.back();
  return s;
}

bool append_truth(std::vector<TruthSample>& series, const TruthSample& s) {
  if (!series.empty() && s.tick <= series.back().tick) return false;
  series.push_back(s);
  return true;
}

std::map<std::string, std::vector<AlertSpan>> alerts_by_recogniser(const std::vector<RaisedAlert>& alerts,
                                                                   const std::string& kind) {
  std::map<std::string, std::vector<AlertSpan>> out;
  for (const RaisedAlert& a : alerts)
    if (a.kind == kind) out[a.recogniser].push_back(a.span);
  if (out.empty()) out[kind] = {};
  return out;
}

}  // namespace usar::trials
