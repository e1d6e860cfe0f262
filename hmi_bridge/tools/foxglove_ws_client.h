#pragma once
// The Foxglove WebSocket client side that the project's own tools share (the bridge's
// load bench, the fleet bench, the fault injection): the subprotocol handshake,
// subscribing to channels by topic once the bridge advertised them, and decoding the
// server's binary MessageData frames. Synchronous Boost.Beast, one connection per caller.
#include <boost/asio/connect.hpp>
#include <boost/asio/ip/tcp.hpp>
#include <boost/beast/core.hpp>
#include <boost/beast/websocket.hpp>
#include <nlohmann/json.hpp>

#include <cstdint>
#include <cstring>
#include <functional>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

namespace usar::bridge::foxglove_client {

using Stream = boost::beast::websocket::stream<boost::asio::ip::tcp::socket>;

/// The WebSocket handshake on a connected socket, offering the foxglove.websocket.v1 subprotocol.
inline void handshake(Stream& ws, int port) {
  ws.set_option(boost::beast::websocket::stream_base::decorator([](boost::beast::websocket::request_type& req) {
    req.set(boost::beast::http::field::sec_websocket_protocol, "foxglove.websocket.v1");
  }));
  ws.handshake("127.0.0.1:" + std::to_string(port), "/");
}

/// Reads the server's messages until every topic of `topics` has been advertised, then
/// subscribes to them with subscription ids 1, 2, ... in the order of `topics`. Returns
/// their channel ids, or nothing if `stop()` became true first. Messages read meanwhile
/// (status, other advertisements) are dropped.
inline std::optional<std::vector<std::uint32_t>> subscribe_topics(Stream& ws, const std::vector<std::string_view>& topics,
                                                                  const std::function<bool()>& stop = {}) {
  std::vector<std::optional<std::uint32_t>> channel(topics.size());
  auto missing = [&] {
    for (const auto& c : channel)
      if (!c) return true;
    return false;
  };
  boost::beast::flat_buffer buf;
  while (missing()) {
    if (stop && stop()) return std::nullopt;
    ws.read(buf);
    const auto j = nlohmann::json::parse(boost::beast::buffers_to_string(buf.data()), nullptr, false);
    buf.consume(buf.size());
    if (!j.is_object() || j.value("op", "") != "advertise" || !j.contains("channels")) continue;
    for (const auto& c : j["channels"])
      for (std::size_t i = 0; i < topics.size(); ++i)
        if (c.value("topic", "") == topics[i] && c.contains("id")) channel[i] = c["id"].get<std::uint32_t>();
  }
  nlohmann::json subs = nlohmann::json::array();
  std::vector<std::uint32_t> ids;
  for (std::size_t i = 0; i < topics.size(); ++i) {
    subs.push_back({{"id", i + 1}, {"channelId", *channel[i]}});
    ids.push_back(*channel[i]);
  }
  ws.text(true);
  ws.write(boost::asio::buffer(nlohmann::json{{"op", "subscribe"}, {"subscriptions", subs}}.dump()));
  return ids;
}

/// One MessageData frame of the server (opcode 0x01, subscription id, timestamp, payload).
struct MessageData {
  std::uint32_t subscription = 0;
  std::string_view payload;  ///< the channel's encoding (CDR with its header here); a view into the frame
};

/// The frame as MessageData, or nothing for a text frame or another binary opcode.
inline std::optional<MessageData> message_data(bool text, std::string_view frame) {
  if (text || frame.size() < 13 || frame[0] != 0x01) return std::nullopt;
  MessageData m;
  std::memcpy(&m.subscription, frame.data() + 1, 4);  // little-endian, as the protocol and this host
  m.payload = frame.substr(13);
  return m;
}

}  // namespace usar::bridge::foxglove_client
