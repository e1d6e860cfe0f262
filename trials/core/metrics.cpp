#include "trials/core/metrics.h"

#include <cmath>

namespace usar::trials {

std::uint64_t TrialSample::thesis_interactions() const {
  std::uint64_t n = 0;
  for (const char* k : {"waypoint_add", "waypoint_gain", "waypoint_clear"}) {
    auto it = interactions_by_kind.find(k);
    if (it != interactions_by_kind.end()) n += it->second;
  }
  return n;
}

MetricsRecorder::MetricsRecorder(const sim::World& world, Params p)
    : world_(world), p_(p), coverage_(world, p.coverage) {}

void MetricsRecorder::on_robot_tick(const std::string& id, const Pose2D& pose, double commanded, double tick_s) {
  coverage_.observe(pose);
  auto it = last_pose_.find(id);
  if (it != last_pose_.end()) {
    const double moved = (pose.position() - it->second.position()).norm();
    if (commanded > p_.immobile_commanded_mps && moved < p_.immobile_moved_m) immobile_s_ += tick_s;
    it->second = pose;
  } else {
    last_pose_.emplace(id, pose);
  }
}

void MetricsRecorder::set_interactions(std::uint64_t total, std::map<std::string, std::uint64_t> by_kind) {
  interactions_ = total;
  by_kind_ = std::move(by_kind);
}

void RegistryHistory::add(std::uint32_t victim_id, Tick decided, const RegistryEntry& e) {
  versions_[victim_id].emplace_back(decided, e);
}

std::vector<RegistryEntry> RegistryHistory::as_of(Tick k) const {
  std::vector<RegistryEntry> out;
  for (const auto& [id, versions] : versions_) {
    const std::pair<Tick, RegistryEntry>* best = nullptr;
    for (const auto& v : versions)
      if (v.first <= k && (best == nullptr || v.first >= best->first)) best = &v;
    if (best != nullptr) out.push_back(best->second);
  }
  return out;
}

void InteractionHistory::add(Tick counted, std::uint64_t total, std::map<std::string, std::uint64_t> by_kind) {
  versions_.push_back({counted, total, std::move(by_kind)});
}

void InteractionHistory::apply_as_of(Tick k, TrialSample& s) const {
  const Version* best = nullptr;
  for (const auto& v : versions_)
    if (v.tick <= k && (best == nullptr || v.tick >= best->tick)) best = &v;
  s.interactions = best ? best->total : 0;
  s.interactions_by_kind = best ? best->by_kind : std::map<std::string, std::uint64_t>{};
}

TrialSample MetricsRecorder::sample(double t) const {
  TrialSample s;
  s.time_s = t;
  s.coverage = coverage_.coverage();
  s.time_immobile_s = immobile_s_;
  s.interactions = interactions_;
  s.interactions_by_kind = by_kind_;
  return s;
}

void MetricsRecorder::score_victims(const std::vector<RegistryEntry>& registry, TrialSample& s) const {
  s.victims_correct = s.real_correct = s.negative_correct = s.misclassified = 0;
  for (const sim::Victim& v : world_.victims) {
    bool correct = false, wrong = false;
    for (const RegistryEntry& e : registry) {
      if ((e.position - v.position).norm() > p_.victim_match_m || e.label == VictimLabel::kUnknown) continue;
      const bool says_real = e.label == VictimLabel::kReal;
      (says_real == v.real ? correct : wrong) = true;
    }
    if (correct) {
      ++s.victims_correct;
      ++(v.real ? s.real_correct : s.negative_correct);
    } else if (wrong) {
      ++s.misclassified;
    }
  }
}

}  // namespace usar::trials
