#include "common/dds/topics.h"

#include <algorithm>
#include <cctype>
#include <stdexcept>
#include <string>

namespace usar::dds {
namespace {

bool matches(std::string_view pattern, std::string_view name) {
  constexpr std::string_view kPlaceholder = "{robot}";
  const auto pos = pattern.find(kPlaceholder);
  if (pos == std::string_view::npos) return pattern == name;
  const std::string_view prefix = pattern.substr(0, pos);
  const std::string_view suffix = pattern.substr(pos + kPlaceholder.size());
  if (name.size() <= prefix.size() + suffix.size()) return false;
  if (name.substr(0, prefix.size()) != prefix) return false;
  if (name.substr(name.size() - suffix.size()) != suffix) return false;
  const std::string_view middle = name.substr(prefix.size(), name.size() - prefix.size() - suffix.size());
  for (char c : middle)
    if (!(std::isalnum(static_cast<unsigned char>(c)) || c == '_')) return false;
  return true;
}

}  // namespace

const TopicInfo* find_topic(std::string_view name) {
  for (const auto& t : kTopics)
    if (matches(t.name, name)) return &t;
  return nullptr;
}

QosRole endpoint_role(const TopicInfo& t, QosRole role, bool lockstep) {
  if (!lockstep) return role;
  // A liveliness lease is wall time: in lockstep a live writer is silent for as long as the sim
  // holds a tick (waiting, however long, for a slow peer), so under load a controller's status
  // writer "lost liveliness" at some ticks of one run and not of another, and the intervention
  // service raised controller_offline alerts by the machine's load. The lockstep's own rule for a
  // peer that is gone is its writer unmatched (it left, or its participant's discovery lease ran
  // out: common/lockstep/peer_wait.h); Fast DDS reports that as a liveliness change too.
  role.lease_s = 0.0;
  if (t.lockstep.durable) role.durability = Durability::kTransientLocal;
  role.history_depth = std::max(role.history_depth, t.lockstep.history);
  return role;
}

std::string describe(const LockstepQos& q) {
  std::string out;
  if (q.durable) out = "durable";
  if (q.history > 0) out += (out.empty() ? "" : ", ") + std::string("keep last ") + std::to_string(q.history);
  return out.empty() ? "-" : out;
}

std::string per_robot(std::string_view pattern, std::string_view robot_id) {
  std::string out(pattern);
  const auto pos = out.find("{robot}");
  if (pos != std::string::npos) out.replace(pos, 7, robot_id);
  return out;
}

std::string robot_partition(std::string_view robot_id) {
  const bool ok = !robot_id.empty() && std::all_of(robot_id.begin(), robot_id.end(), [](char c) {
    return std::isalnum(static_cast<unsigned char>(c)) || c == '_' || c == '.' || c == '-';
  });
  if (!ok)
    throw std::runtime_error("robot id '" + std::string(robot_id) +
                             "' cannot name a DDS Security partition: allowed are letters, digits, '_', '.', '-'");
  return "robot/" + std::string(robot_id);
}

}  // namespace usar::dds
