#pragma once

#include <cstdint>
#include <deque>
#include <memory>
#include <mutex>
#include <optional>
#include <string>

namespace usar::bridge {

/// One frame for one WebSocket client: an optional per-client prefix (the
/// Message Data header with the client's subscription id) and a payload
/// shared between all clients (never copied per client).
struct Frame {
  std::shared_ptr<const std::string> data;
  bool binary = true;
  bool droppable = true;  ///< visualisation and high-rate data; control messages are not
  std::string prefix;     ///< sent before `data` in the same WebSocket message
};

/// A bounded per-client send queue: a slow or dead client never slows the
/// fleet. When full, the oldest droppable frame is discarded to make room;
/// if nothing can be dropped the push fails and the caller disconnects the
/// client. Producers (DDS threads) never wait on the consumer (socket I/O).
class OutboundQueue {
 public:
  explicit OutboundQueue(std::size_t capacity) : capacity_(capacity) {}

  /// False if the queue is full of frames that may not be dropped.
  bool push(Frame f);
  std::optional<Frame> pop();
  std::size_t size() const;
  std::uint64_t dropped() const;

 private:
  mutable std::mutex mutex_;
  std::size_t capacity_;
  std::deque<Frame> frames_;
  std::uint64_t dropped_ = 0;
};

}  // namespace usar::bridge
