#pragma once

#include <fastdds/rtps/common/SerializedPayload.h>

#include <cstdint>
#include <map>
#include <mutex>
#include <string>
#include <string_view>

#include "common/dds/cdr.h"
#include "hmi_bridge/server/ws_server.h"

namespace usar::bridge {

using dds::to_cdr;

/// The latest CDR payload of every instance of the durable channels, so a
/// WebSocket client that subscribes late receives the current state at once
/// (as a DDS late joiner would from TRANSIENT_LOCAL history).
class LatestPerInstance {
 public:
  void put(std::uint32_t channel, const std::string& key, std::string payload) {
    std::lock_guard<std::mutex> l(m_);
    cache_[channel][key] = std::move(payload);
  }
  /// Drops one instance (the DDS instance was disposed: a late subscriber must not get it).
  void erase(std::uint32_t channel, const std::string& key) {
    std::lock_guard<std::mutex> l(m_);
    auto it = cache_.find(channel);
    if (it != cache_.end()) it->second.erase(key);
  }
  std::size_t size(std::uint32_t channel) const {
    std::lock_guard<std::mutex> l(m_);
    auto it = cache_.find(channel);
    return it == cache_.end() ? 0 : it->second.size();
  }
  void send_to(WsServer& ws, std::uint64_t client, std::uint32_t channel, std::uint64_t ts) const {
    std::lock_guard<std::mutex> l(m_);
    auto it = cache_.find(channel);
    if (it == cache_.end()) return;
    for (const auto& [key, payload] : it->second) ws.publish_to(client, channel, ts, payload);
  }

 private:
  mutable std::mutex m_;
  std::map<std::uint32_t, std::map<std::string, std::string>> cache_;
};

}  // namespace usar::bridge
