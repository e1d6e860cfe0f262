#include "hmi_bridge/core/route_gate.h"

namespace usar::bridge {

std::vector<std::pair<Route, OperatorCommand>> RouteGate::status_from(const std::string& robot,
                                                                      const ParticipantKey& p) {
  if (down_.count(p)) return {};  // a late sample of a controller a supervisor declared gone
  auto it = status_participant_.find(robot);
  if (it != status_participant_.end() && it->second == p) return {};
  status_participant_[robot] = p;
  return release();
}

std::vector<std::pair<Route, OperatorCommand>> RouteGate::reader_changed(Route route, const ParticipantKey& p,
                                                                         bool matched) {
  const auto key = std::make_pair(route, p);
  if (matched) {
    ++matched_[key];
    return release();
  }
  auto it = matched_.find(key);
  if (it != matched_.end() && --it->second <= 0) matched_.erase(it);
  return {};
}

RouteGate::State RouteGate::state(Route route, const std::string& robot) const {
  if (route == Route::kIntervention) return State::kUp;
  auto it = status_participant_.find(robot);
  if (it == status_participant_.end()) return State::kNoStatus;
  return matched_.count({route, it->second}) > 0 ? State::kUp : State::kNoMatchedReader;
}

void RouteGate::hold(Route route, const OperatorCommand& c) {
  const auto& h = header(c);
  const std::uint64_t n = next_++;
  held_.emplace(n, Held{route, c});
  held_by_key_[{h.operator_id, h.command_id}] = n;
}

std::optional<std::string> RouteGate::drop(const std::pair<std::string, std::string>& key) {
  auto k = held_by_key_.find(key);
  if (k == held_by_key_.end()) return std::nullopt;
  auto it = held_.find(k->second);
  held_by_key_.erase(k);
  if (it == held_.end()) return std::nullopt;
  const State s = state(it->second.route, header(it->second.command).robot_id);
  held_.erase(it);
  return reason(s == State::kUp ? State::kNoMatchedReader : s);  // kUp cannot be held: released at once
}

std::string RouteGate::reason(State s) {
  switch (s) {
    case State::kNoStatus:
      return "controller is not reachable yet (no status from it)";
    case State::kNoMatchedReader:
    case State::kUp:
      break;
  }
  return "controller is not reachable yet (no matched reader)";
}

RouteGate::Recipient RouteGate::recipient(Route route, const std::string& robot) const {
  Recipient r{route, robot, {}};
  if (route == Route::kIntervention) {
    for (const auto& [key, n] : matched_)
      if (key.first == Route::kIntervention && !down_.count(key.second)) r.participants.push_back(key.second);
    return r;
  }
  if (state(route, robot) != State::kUp) return r;
  const ParticipantKey& p = status_participant_.at(robot);
  if (!down_.count(p)) r.participants.push_back(p);
  return r;
}

bool RouteGate::reaches(const Recipient& r) const {
  if (r.route == Route::kIntervention) {
    for (const auto& p : r.participants)
      if (matched_.count({Route::kIntervention, p}) && !down_.count(p)) return true;
    return false;
  }
  if (r.participants.empty()) return false;
  const ParticipantKey& p = r.participants.front();
  const auto it = status_participant_.find(r.robot);
  return it != status_participant_.end() && it->second == p && matched_.count({r.route, p}) > 0 && !down_.count(p);
}

void RouteGate::controller_down(const std::string& robot) {
  running_.erase(robot);
  const auto it = status_participant_.find(robot);
  if (it != status_participant_.end()) down_.insert(it->second);
}

void RouteGate::controller_running(const std::string& robot) { running_.insert(robot); }

bool RouteGate::held_for_running(const std::pair<std::string, std::string>& key) const {
  const auto k = held_by_key_.find(key);
  if (k == held_by_key_.end()) return false;
  const auto it = held_.find(k->second);
  return it != held_.end() && running_.count(header(it->second.command).robot_id) > 0;
}

void RouteGate::intervention_down() {
  for (const auto& [key, n] : matched_)
    if (key.first == Route::kIntervention) down_.insert(key.second);
}

std::vector<std::pair<Route, OperatorCommand>> RouteGate::release() {
  std::vector<std::pair<Route, OperatorCommand>> out;
  for (auto it = held_.begin(); it != held_.end();) {
    const auto& h = header(it->second.command);
    if (state(it->second.route, h.robot_id) != State::kUp) {
      ++it;
      continue;
    }
    held_by_key_.erase({h.operator_id, h.command_id});
    out.emplace_back(it->second.route, std::move(it->second.command));
    it = held_.erase(it);
  }
  return out;
}

}  // namespace usar::bridge
