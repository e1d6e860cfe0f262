#pragma once

#include <cstdint>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <string>
#include <string_view>
#include <variant>
#include <vector>

namespace usar::bridge::foxglove {

// The Foxglove WebSocket protocol (subprotocol foxglove.websocket.v1,
// https://github.com/foxglove/ws-protocol/blob/main/docs/spec.md): message
// encoding and decoding and the per-connection state, without any I/O.

inline constexpr const char* kSubprotocol = "foxglove.websocket.v1";

/// A channel the server advertises.
struct Channel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;         ///< "cdr" (DDS passthrough) or "json" (Foxglove schemas)
  std::string schema_name;      ///< e.g. usar_msgs::msg::dds_::RobotStatus_, foxglove.Grid
  std::string schema;           ///< IDL text or JSON Schema
  std::string schema_encoding;  ///< "omgidl" or "jsonschema"
};

/// A channel a client advertises for clientPublish.
struct ClientChannel {
  std::uint32_t id = 0;
  std::string topic;
  std::string encoding;
  std::string schema_name;
};

std::string server_info(const std::string& name, const std::vector<std::string>& capabilities,
                        const std::vector<std::string>& supported_encodings, const std::string& session_id,
                        const std::map<std::string, std::string>& metadata);
std::string advertise(const std::vector<Channel>& channels);
std::string unadvertise(const std::vector<std::uint32_t>& ids);
enum class StatusLevel { kInfo = 0, kWarning = 1, kError = 2 };
std::string status(StatusLevel level, const std::string& message);

/// Binary Message Data frame: 0x01, uint32 subscription id, uint64 timestamp (ns), payload (little-endian).
std::string message_data(std::uint32_t subscription_id, std::uint64_t timestamp_ns, std::string_view payload);
/// Just the 13-byte header of a Message Data frame (the payload follows it).
std::string message_data_header(std::uint32_t subscription_id, std::uint64_t timestamp_ns);
/// Binary Time frame: 0x02, uint64 timestamp (ns).
std::string time_frame(std::uint64_t timestamp_ns);

struct Subscribe {
  std::vector<std::pair<std::uint32_t, std::uint32_t>> subscriptions;  ///< (subscription id, channel id)
};
struct Unsubscribe {
  std::vector<std::uint32_t> subscription_ids;
};
struct ClientAdvertise {
  std::vector<ClientChannel> channels;
};
struct ClientUnadvertise {
  std::vector<std::uint32_t> channel_ids;
};
struct Unsupported {
  std::string op;
};
struct ParseError {
  std::string message;
};
using ClientText = std::variant<Subscribe, Unsubscribe, ClientAdvertise, ClientUnadvertise, Unsupported, ParseError>;

/// Parses a client's text frame. Malformed input gives ParseError with the reason; never throws.
ClientText parse_client_text(std::string_view text);

struct ClientData {
  std::uint32_t channel_id = 0;
  std::string_view payload;
};
/// Parses a client's binary frame (Client Message Data); ParseError otherwise.
std::variant<ClientData, ParseError> parse_client_binary(std::string_view frame);

/// One connection's protocol state: its subscriptions and advertised client
/// channels. Thread-safe: DDS threads ask subscriptions_for() while the
/// connection's I/O thread applies the client's requests.
class Session {
 public:
  /// Applies a client text frame. `known_channel` says whether a server
  /// channel id exists; `encodings` are what clientPublish accepts. Returns
  /// the frames to send back (status messages for refused requests).
  /// `added` (if given) receives the (subscription id, channel id) pairs that
  /// were newly subscribed, so the server can send their current state.
  std::vector<std::string> on_text(std::string_view text, const std::set<std::uint32_t>& known_channels,
                                   const std::vector<std::string>& encodings,
                                   std::vector<std::pair<std::uint32_t, std::uint32_t>>* added = nullptr);

  /// Subscription ids this client has on a channel (normally zero or one).
  std::vector<std::uint32_t> subscriptions_for(std::uint32_t channel_id) const;
  /// Whether this client subscribes to any channel in [first, first + count).
  bool subscribes_in(std::uint32_t first, std::uint32_t count) const;
  /// The advertised client channel, if any.
  std::optional<ClientChannel> client_channel(std::uint32_t id) const;
  std::size_t subscription_count() const;

 private:
  mutable std::mutex mutex_;
  std::map<std::uint32_t, std::uint32_t> subs_;  ///< subscription id -> channel id
  std::map<std::uint32_t, ClientChannel> client_channels_;
};

}  // namespace usar::bridge::foxglove
