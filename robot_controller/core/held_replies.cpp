#include "robot_controller/core/held_replies.h"

#include <algorithm>
#include <utility>

namespace usar::controller {

std::optional<HeldReply> HeldReplies::offer(HeldReply reply, bool changed, std::uint64_t settled) {
  const bool behind_held = per_robot_.count(reply.robot_id) > 0;
  if (!behind_held && !(changed && reply.revision > settled)) return reply;
  std::uint64_t& last = last_revision_[reply.robot_id];
  if (!behind_held) last = 0;  // a fresh stretch of held replies for this robot
  // An unchanged reply behind held ones waits for the newest of them, to keep the robot's order.
  reply.revision = std::max(changed ? reply.revision : 0, last);
  last = reply.revision;
  ++per_robot_[reply.robot_id];
  held_.push_back(std::move(reply));
  return std::nullopt;
}

}  // namespace usar::controller
