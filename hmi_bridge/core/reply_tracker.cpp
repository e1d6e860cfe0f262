#include "hmi_bridge/core/reply_tracker.h"

#include <cstdio>

namespace usar::bridge {

void ReplyTracker::forward(const OperatorCommand& c, Clock::time_point now) {
  const auto& h = header(c);
  pending_[{h.operator_id, h.command_id}] = Pending{reject(c, {}), now + timeout_, now + live_wait_, {}, {}};
}

void ReplyTracker::forward_group(const OperatorCommand& c,
                                 const std::vector<std::pair<std::string, std::string>>& members,
                                 Clock::time_point now) {
  const auto& h = header(c);
  Group g{reject(c, {}), members.size(), {}};
  groups_[{h.operator_id, h.command_id}] = g;
  for (const auto& [id, label] : members)
    pending_[{h.operator_id, id}] = Pending{reject(c, {}), now + timeout_, now + live_wait_, h.command_id, label};
}

std::optional<Reply> ReplyTracker::finish_member(const Pending& p, bool accepted, const std::string& why) {
  auto g = groups_.find({p.template_reply.operator_id, p.group});
  if (g == groups_.end()) return std::nullopt;
  if (!accepted) g->second.refusals.push_back(p.member + ": " + why);
  if (--g->second.outstanding > 0) return std::nullopt;
  Reply r = g->second.template_reply;
  r.accepted = g->second.refusals.empty();
  for (const auto& x : g->second.refusals) r.reason += (r.reason.empty() ? "" : "; ") + x;
  groups_.erase(g);
  return r;
}

std::optional<Reply> ReplyTracker::complete(const Reply& verdict) {
  auto it = pending_.find({verdict.operator_id, verdict.command_id});
  if (it == pending_.end()) return std::nullopt;
  if (!it->second.group.empty()) {
    const Pending p = it->second;
    pending_.erase(it);
    return finish_member(p, verdict.accepted, verdict.reason);
  }
  Reply r = it->second.template_reply;
  r.accepted = verdict.accepted;
  r.reason = verdict.reason;
  r.detail = verdict.detail;
  pending_.erase(it);
  return r;
}

std::vector<Reply> ReplyTracker::expire(Clock::time_point now, const HeldReason& held, const Alive& alive) {
  std::vector<Reply> out;
  for (auto it = pending_.begin(); it != pending_.end();) {
    if (it->second.deadline > now) {
      ++it;
      continue;
    }
    // Before `held`, which drops a held forward: one still waited for stays held.
    const bool live = live_wait_ > timeout_ && alive && alive(it->first);
    if (live && it->second.live_deadline > now) {
      ++it;
      continue;
    }
    char buf[32];
    std::snprintf(buf, sizeof buf, "%.3g", std::chrono::duration<double>(live ? live_wait_ : timeout_).count());
    const std::optional<std::string> unsent = held ? held(it->first) : std::nullopt;
    if (!it->second.group.empty()) {
      const Pending p = it->second;
      it = pending_.erase(it);
      if (auto r = finish_member(p, false, unsent ? *unsent : std::string("did not answer within ") + buf + " s"))
        out.push_back(*r);
      continue;
    }
    Reply r = it->second.template_reply;
    r.accepted = false;
    const std::string who = r.command_kind == "alert" ? std::string("the intervention service") : r.robot_id;
    if (unsent)
      r.reason = who + "'s " + *unsent + " after " + buf + " s; the command was not sent";
    else
      r.reason = who + " did not answer within " + buf + " s; the command may not have been applied";
    out.push_back(std::move(r));
    it = pending_.erase(it);
  }
  return out;
}

}  // namespace usar::bridge
