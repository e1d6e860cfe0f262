#include "tests/support/scripted_operator.h"

#include <algorithm>

#include "common/dds/topics.h"

namespace usar::testing {

namespace msg = usar_msgs::msg::dds_;

namespace {

/// Writer options that count the times the writer matched a new reader in `events`.
template <class PubSubT>
typename dds::Writer<PubSubT>::Options counting_matches(std::atomic<int>& events) {
  typename dds::Writer<PubSubT>::Options o;
  o.on_matched = [&events, last = std::make_shared<int>(0)](int matched) {
    if (matched > *last) ++events;
    *last = matched;
  };
  return o;
}

}  // namespace

ScriptedOperator::ScriptedOperator(dds::Participant& p, std::string operator_id, ScriptedOperatorOptions options)
    : operator_id_(std::move(operator_id)),
      options_(std::move(options)),
      // Every reply kept (the topic keeps the latest per operator; a burst must not overwrite one unread).
      replies_(p, dds::topic::kOpReplies, 256, options_.durable_replies),
      registry_(p, dds::topic::kVictimRegistry, [](const msg::VictimRecord_& r) { return std::to_string(r.victim_id()); }),
      waypoints_(p, dds::topic::kOpWaypoints, counting_matches<msg::WaypointCommand_PubSubType>(waypoint_matches_)),
      behaviour_(p, dds::topic::kOpBehaviour, counting_matches<msg::BehaviourCommand_PubSubType>(behaviour_matches_)),
      labels_(p, dds::topic::kOpLabel, counting_matches<msg::VictimLabelCommand_PubSubType>(label_matches_)) {}

bool ScriptedOperator::matched() const {
  return waypoints_.matched() > 0 && behaviour_.matched() > 0 && labels_.matched() > 0 && replies_.matched() > 0;
}

int ScriptedOperator::bridge_matches() const {
  return std::min({waypoint_matches_.load(), behaviour_matches_.load(), label_matches_.load()});
}

template <class W, class M>
std::optional<ScriptedOperator::Reply> ScriptedOperator::send(W& writer, M m) {
  m.operator_id(operator_id_);
  const auto r = request(
      replies_,
      [&](const std::string& id) {
        m.command_id(id);
        sent_.push_back(id);
        writer.write(m);
      },
      options_.resend, options_.deadline, options_.id_prefix);
  if (!r) {
    ++unanswered_;
    return r;
  }
  ++answered_;
  if (r->status() == msg::REPLY_ACCEPTED)
    accepted_.push_back(r->command_id());
  else
    ++refusals_[r->command_kind() + ": " + r->reason()];
  return r;
}

std::optional<ScriptedOperator::Reply> ScriptedOperator::waypoint(const std::string& robot, double x, double y) {
  msg::WaypointCommand_ w;
  w.action(msg::WAYPOINT_ADD);
  w.robot_id(robot);
  msg::Point2D_ pt;
  pt.x(x);
  pt.y(y);
  w.points().push_back(pt);
  return send(waypoints_, w);
}

std::optional<ScriptedOperator::Reply> ScriptedOperator::clear_waypoints(const std::string& robot) {
  msg::WaypointCommand_ w;
  w.action(msg::WAYPOINT_CLEAR);
  w.robot_id(robot);
  return send(waypoints_, w);
}

std::optional<ScriptedOperator::Reply> ScriptedOperator::set_param(const std::string& robot, const std::string& behaviour,
                                                                   const std::string& schema, const std::string& param,
                                                                   double value) {
  msg::BehaviourCommand_ b;
  b.action(msg::BEHAVIOUR_SET_PARAM);
  b.robot_id(robot);
  b.behaviour(behaviour);
  b.schema(schema);
  b.param(param);
  b.value(value);
  return send(behaviour_, b);
}

std::optional<ScriptedOperator::Reply> ScriptedOperator::label(std::uint32_t victim_id, msg::VictimLabel_ label) {
  msg::VictimLabelCommand_ l;
  l.victim_id(victim_id);
  l.label(label);
  return send(labels_, l);
}

std::map<std::uint32_t, msg::VictimRecord_> ScriptedOperator::registry() const {
  std::map<std::uint32_t, msg::VictimRecord_> out;
  for (auto& [key, r] : registry_.all()) out[r.victim_id()] = r;
  return out;
}

std::vector<std::pair<std::string, std::size_t>> ScriptedOperator::not_answered_once() const {
  std::map<std::string, std::size_t> counts;
  for (const auto& id : accepted_) counts[id] = 0;
  for (const auto& r : replies_.get())
    if (auto it = counts.find(r.command_id()); it != counts.end()) ++it->second;
  std::vector<std::pair<std::string, std::size_t>> out;
  for (const auto& [id, n] : counts)
    if (n != 1) out.emplace_back(id, n);
  return out;
}

}  // namespace usar::testing
