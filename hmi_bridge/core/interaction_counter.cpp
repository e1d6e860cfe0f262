#include "hmi_bridge/core/interaction_counter.h"

namespace usar::bridge {

void InteractionCounter::count(const std::string& op, const std::string& robot, const std::string& kind) {
  ++counts_[{op, robot, kind}];
  ++version_;
}

bool InteractionCounter::joystick(const std::string& op, const std::string& robot, bool released,
                                  Clock::time_point now) {
  StickState& s = sticks_[{op, robot}];
  bool counted = false;
  if (!released && (!s.deflected || (idle_ && now - s.last > *idle_))) {
    count(op, robot, "joystick");
    counted = true;
  }
  s.deflected = !released;
  s.last = now;
  return counted;
}

void InteractionCounter::rejected(const std::string& op) {
  ++rejected_[op];
  ++version_;
}

std::vector<InteractionCounter::Snapshot> InteractionCounter::snapshot() const {
  std::map<std::string, Snapshot> by_op;
  for (const auto& [key, n] : counts_) {
    const auto& [op, robot, kind] = key;
    Snapshot& s = by_op[op];
    s.operator_id = op;
    s.total += n;
    s.entries.push_back({robot, kind, n});
  }
  for (const auto& [op, n] : rejected_) {
    Snapshot& s = by_op[op];
    s.operator_id = op;
    s.rejected = n;
  }
  std::vector<Snapshot> out;
  for (auto& [op, s] : by_op) out.push_back(std::move(s));
  return out;
}

void InteractionCounter::restore(const std::vector<Snapshot>& snapshots) {
  counts_.clear();
  rejected_.clear();
  sticks_.clear();
  for (const Snapshot& s : snapshots) {
    for (const Entry& e : s.entries) counts_[{s.operator_id, e.robot_id, e.kind}] = e.count;
    if (s.rejected > 0) rejected_[s.operator_id] = s.rejected;
  }
  ++version_;
}

std::uint64_t InteractionCounter::total(const std::string& op) const {
  std::uint64_t t = 0;
  for (const auto& [key, n] : counts_)
    if (std::get<0>(key) == op) t += n;
  return t;
}

std::uint64_t InteractionCounter::count_of(const std::string& op, const std::string& robot,
                                           const std::string& kind) const {
  auto it = counts_.find({op, robot, kind});
  return it == counts_.end() ? 0 : it->second;
}

}  // namespace usar::bridge
