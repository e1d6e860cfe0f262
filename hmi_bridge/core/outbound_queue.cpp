#include "hmi_bridge/core/outbound_queue.h"

namespace usar::bridge {

bool OutboundQueue::push(Frame f) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (frames_.size() >= capacity_) {
    bool made_room = false;
    for (auto it = frames_.begin(); it != frames_.end(); ++it)
      if (it->droppable) {
        frames_.erase(it);
        ++dropped_;
        made_room = true;
        break;
      }
    if (!made_room) {
      if (f.droppable) {
        ++dropped_;
        return true;  // the new frame is the one dropped
      }
      return false;
    }
  }
  frames_.push_back(std::move(f));
  return true;
}

std::optional<Frame> OutboundQueue::pop() {
  std::lock_guard<std::mutex> lock(mutex_);
  if (frames_.empty()) return std::nullopt;
  Frame f = std::move(frames_.front());
  frames_.pop_front();
  return f;
}

std::size_t OutboundQueue::size() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return frames_.size();
}

std::uint64_t OutboundQueue::dropped() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return dropped_;
}

}  // namespace usar::bridge
