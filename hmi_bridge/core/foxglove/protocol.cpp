#include "hmi_bridge/core/foxglove/protocol.h"

#include <nlohmann/json.hpp>

namespace usar::bridge::foxglove {

using nlohmann::json;

std::string server_info(const std::string& name, const std::vector<std::string>& capabilities,
                        const std::vector<std::string>& encodings, const std::string& session_id,
                        const std::map<std::string, std::string>& metadata) {
  json j{{"op", "serverInfo"},          {"name", name},          {"capabilities", capabilities},
         {"supportedEncodings", encodings}, {"sessionId", session_id}, {"metadata", metadata}};
  return j.dump();
}

std::string advertise(const std::vector<Channel>& channels) {
  json list = json::array();
  for (const auto& c : channels)
    list.push_back({{"id", c.id},
                    {"topic", c.topic},
                    {"encoding", c.encoding},
                    {"schemaName", c.schema_name},
                    {"schema", c.schema},
                    {"schemaEncoding", c.schema_encoding}});
  return json{{"op", "advertise"}, {"channels", list}}.dump();
}

std::string unadvertise(const std::vector<std::uint32_t>& ids) {
  return json{{"op", "unadvertise"}, {"channelIds", ids}}.dump();
}

std::string status(StatusLevel level, const std::string& message) {
  return json{{"op", "status"}, {"level", static_cast<int>(level)}, {"message", message}}.dump();
}

namespace {

void put_u32(std::string& s, std::uint32_t v) {
  for (int i = 0; i < 4; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}
void put_u64(std::string& s, std::uint64_t v) {
  for (int i = 0; i < 8; ++i) s.push_back(static_cast<char>((v >> (8 * i)) & 0xff));
}

bool get_u32_array(const json& j, const char* key, std::vector<std::uint32_t>& out, std::string& err) {
  if (!j.contains(key) || !j[key].is_array()) {
    err = std::string("'") + key + "' must be an array of ids";
    return false;
  }
  for (const auto& v : j[key]) {
    if (!v.is_number_unsigned() || v.get<std::uint64_t>() > 0xffffffffull) {
      err = std::string("'") + key + "' must contain unsigned 32-bit ids";
      return false;
    }
    out.push_back(v.get<std::uint32_t>());
  }
  return true;
}

bool get_u32(const json& j, const char* key, std::uint32_t& out, std::string& err) {
  if (!j.contains(key) || !j[key].is_number_unsigned() || j[key].get<std::uint64_t>() > 0xffffffffull) {
    err = std::string("'") + key + "' must be an unsigned 32-bit number";
    return false;
  }
  out = j[key].get<std::uint32_t>();
  return true;
}

bool get_string(const json& j, const char* key, std::string& out, std::string& err, bool required = true) {
  if (!j.contains(key)) {
    if (required) err = std::string("'") + key + "' is missing";
    return !required;
  }
  if (!j[key].is_string()) {
    err = std::string("'") + key + "' must be a string";
    return false;
  }
  out = j[key].get<std::string>();
  return true;
}

}  // namespace

std::string message_data(std::uint32_t sub, std::uint64_t ts, std::string_view payload) {
  std::string s;
  s.reserve(13 + payload.size());
  s.push_back(0x01);
  put_u32(s, sub);
  put_u64(s, ts);
  s.append(payload.data(), payload.size());
  return s;
}

std::string message_data_header(std::uint32_t sub, std::uint64_t ts) {
  std::string s;
  s.reserve(13);
  s.push_back(0x01);
  put_u32(s, sub);
  put_u64(s, ts);
  return s;
}

std::string time_frame(std::uint64_t ts) {
  std::string s;
  s.push_back(0x02);
  put_u64(s, ts);
  return s;
}

ClientText parse_client_text(std::string_view text) {
  const json j = json::parse(text.begin(), text.end(), nullptr, false);
  if (j.is_discarded() || !j.is_object()) return ParseError{"not a JSON object"};
  if (!j.contains("op") || !j["op"].is_string()) return ParseError{"missing string field 'op'"};
  const std::string op = j["op"].get<std::string>();
  std::string err;
  if (op == "subscribe") {
    if (!j.contains("subscriptions") || !j["subscriptions"].is_array())
      return ParseError{"subscribe: 'subscriptions' must be an array"};
    Subscribe s;
    for (const auto& e : j["subscriptions"]) {
      std::uint32_t id = 0, ch = 0;
      if (!e.is_object() || !get_u32(e, "id", id, err) || !get_u32(e, "channelId", ch, err))
        return ParseError{"subscribe: " + (err.empty() ? std::string("entries must be objects") : err)};
      s.subscriptions.emplace_back(id, ch);
    }
    return s;
  }
  if (op == "unsubscribe") {
    Unsubscribe u;
    if (!get_u32_array(j, "subscriptionIds", u.subscription_ids, err)) return ParseError{"unsubscribe: " + err};
    return u;
  }
  if (op == "advertise") {
    if (!j.contains("channels") || !j["channels"].is_array()) return ParseError{"advertise: 'channels' must be an array"};
    ClientAdvertise a;
    for (const auto& e : j["channels"]) {
      ClientChannel c;
      if (!e.is_object() || !get_u32(e, "id", c.id, err) || !get_string(e, "topic", c.topic, err) ||
          !get_string(e, "encoding", c.encoding, err) || !get_string(e, "schemaName", c.schema_name, err, false))
        return ParseError{"advertise: " + (err.empty() ? std::string("entries must be objects") : err)};
      a.channels.push_back(std::move(c));
    }
    return a;
  }
  if (op == "unadvertise") {
    ClientUnadvertise u;
    if (!get_u32_array(j, "channelIds", u.channel_ids, err)) return ParseError{"unadvertise: " + err};
    return u;
  }
  return Unsupported{op};
}

std::variant<ClientData, ParseError> parse_client_binary(std::string_view f) {
  if (f.empty()) return ParseError{"empty binary frame"};
  const auto op = static_cast<unsigned char>(f[0]);
  if (op != 0x01) return ParseError{"unsupported binary opcode " + std::to_string(op) + " (only 1: client message data)"};
  if (f.size() < 5) return ParseError{"client message data shorter than its 5-byte header"};
  std::uint32_t id = 0;
  for (int i = 0; i < 4; ++i) id |= static_cast<std::uint32_t>(static_cast<unsigned char>(f[1 + i])) << (8 * i);
  return ClientData{id, f.substr(5)};
}

std::vector<std::string> Session::on_text(std::string_view text, const std::set<std::uint32_t>& known,
                                          const std::vector<std::string>& encodings,
                                          std::vector<std::pair<std::uint32_t, std::uint32_t>>* added) {
  std::vector<std::string> replies;
  const ClientText msg = parse_client_text(text);
  std::lock_guard<std::mutex> lock(mutex_);
  if (auto* s = std::get_if<Subscribe>(&msg)) {
    for (const auto& [sub, ch] : s->subscriptions) {
      if (known.count(ch) == 0) {
        replies.push_back(status(StatusLevel::kError, "subscribe: unknown channel " + std::to_string(ch)));
        continue;
      }
      if (subs_.count(sub) != 0) {
        replies.push_back(status(StatusLevel::kError, "subscribe: subscription id " + std::to_string(sub) + " is in use"));
        continue;
      }
      bool dup = false;
      for (const auto& [id, c] : subs_) dup = dup || c == ch;
      if (dup) {
        replies.push_back(status(StatusLevel::kWarning, "subscribe: already subscribed to channel " + std::to_string(ch)));
        continue;
      }
      subs_[sub] = ch;
      if (added != nullptr) added->emplace_back(sub, ch);
    }
  } else if (auto* u = std::get_if<Unsubscribe>(&msg)) {
    for (auto id : u->subscription_ids)
      if (subs_.erase(id) == 0)
        replies.push_back(status(StatusLevel::kWarning, "unsubscribe: unknown subscription id " + std::to_string(id)));
  } else if (auto* a = std::get_if<ClientAdvertise>(&msg)) {
    for (const auto& c : a->channels) {
      bool ok = false;
      for (const auto& e : encodings) ok = ok || e == c.encoding;
      if (!ok) {
        std::string list;
        for (const auto& e : encodings) list += (list.empty() ? "" : ", ") + e;
        replies.push_back(status(StatusLevel::kError, "advertise: encoding '" + c.encoding + "' of client channel " +
                                                          std::to_string(c.id) + " is not supported (supported: " +
                                                          list + ")"));
        continue;
      }
      client_channels_[c.id] = c;
    }
  } else if (auto* cu = std::get_if<ClientUnadvertise>(&msg)) {
    for (auto id : cu->channel_ids)
      if (client_channels_.erase(id) == 0)
        replies.push_back(status(StatusLevel::kWarning, "unadvertise: unknown client channel id " + std::to_string(id)));
  } else if (auto* un = std::get_if<Unsupported>(&msg)) {
    replies.push_back(status(StatusLevel::kWarning, "operation '" + un->op + "' is not supported by this server"));
  } else if (auto* e = std::get_if<ParseError>(&msg)) {
    replies.push_back(status(StatusLevel::kError, "malformed message: " + e->message));
  }
  return replies;
}

std::vector<std::uint32_t> Session::subscriptions_for(std::uint32_t channel_id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  std::vector<std::uint32_t> out;
  for (const auto& [sub, ch] : subs_)
    if (ch == channel_id) out.push_back(sub);
  return out;
}

bool Session::subscribes_in(std::uint32_t first, std::uint32_t count) const {
  std::lock_guard<std::mutex> lock(mutex_);
  for (const auto& [sub, ch] : subs_)
    if (ch >= first && ch - first < count) return true;
  return false;
}

std::optional<ClientChannel> Session::client_channel(std::uint32_t id) const {
  std::lock_guard<std::mutex> lock(mutex_);
  auto it = client_channels_.find(id);
  if (it == client_channels_.end()) return std::nullopt;
  return it->second;
}

std::size_t Session::subscription_count() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return subs_.size();
}

}  // namespace usar::bridge::foxglove
