#pragma once

#include <array>
#include <cstddef>
#include <map>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace usar::bridge {

// Operators authenticated at the bridge's WebSocket and HTTP endpoints (docs/security.md#operators-at-the-bridge):
// a bearer token per operator, known to the bridge only by its SHA-256 digest; the identity a
// connection authenticated as is the operator id of everything it sends. No sockets here: the
// server hands in the request's headers and gets a decision back.

/// The SHA-256 digest of a token.
using TokenDigest = std::array<unsigned char, 32>;

/// SHA-256 of `token`.
TokenDigest token_digest(std::string_view token);
/// 64 hex digits as a digest; nullopt if they are not.
std::optional<TokenDigest> parse_token_digest(std::string_view text);
/// The digest as 64 lower-case hex digits (what a token file holds).
std::string format_token_digest(const TokenDigest& d);
/// A fresh token: 32 bytes from OpenSSL's CSPRNG, base64url without padding (43 characters).
std::string generate_token();

/// Why `operator_id` cannot name an operator (1..64 of A-Z a-z 0-9 _ . -), if it cannot.
std::optional<std::string> invalid_operator_id(std::string_view operator_id);

/// The operator a connection authenticated as.
struct OperatorIdentity {
  std::string operator_id;
};
/// An authentication refused: `reason` is for the client and the log and never holds the token.
struct AuthRefusal {
  std::string reason;
};
using AuthResult = std::variant<OperatorIdentity, AuthRefusal>;

/// Operators' tokens by their digests. With no operators authentication is off.
class Authenticator {
 public:
  Authenticator() = default;
  /// `digests`: operator id -> the digest of its token. Throws std::invalid_argument if an id
  /// is invalid or two operators share a token.
  explicit Authenticator(std::map<std::string, TokenDigest> digests);

  bool enabled() const { return !digests_.empty(); }
  std::size_t operators() const { return digests_.size(); }
  /// The operator whose token `token` is, or why not. Compares the digest with every
  /// operator's in constant time (CRYPTO_memcmp), so timing tells nothing about the tokens.
  AuthResult authenticate(std::optional<std::string_view> token) const;

 private:
  std::map<std::string, TokenDigest> digests_;
};

/// The name of the console's session cookie (HttpOnly, SameSite=Strict; it holds the token).
inline constexpr std::string_view kSessionCookie = "usar_token";
/// Tokens longer than this are refused unread.
inline constexpr std::size_t kMaxTokenBytes = 512;

/// The headers of an HTTP request (or WebSocket upgrade) that carry or qualify credentials.
struct RequestCredentials {
  std::string_view authorization;  ///< "Bearer <token>" (Node clients, curl)
  std::string_view cookie;         ///< the console's session cookie (browsers)
  std::string_view origin;         ///< set by browsers on WebSocket upgrades
  std::string_view host;
  bool websocket = false;          ///< the request is a WebSocket upgrade
};

/// The token a request presents, or why what it presents cannot be used. A cookie on a
/// WebSocket upgrade counts only from the console's own origin (Origin's host:port equal to
/// Host): browsers send cookies with cross-site WebSocket requests too.
std::variant<std::optional<std::string>, AuthRefusal> presented_token(const RequestCredentials& r);

/// presented_token() then authenticate(): the identity of a request or why it has none.
AuthResult authenticate_request(const Authenticator& auth, const RequestCredentials& r);

/// The value of cookie `name` in a Cookie header ("a=1; b=2"), if present.
std::optional<std::string_view> cookie_value(std::string_view cookie_header, std::string_view name);

/// Why a message claiming `claimed` is refused on a connection authenticated as `who`, if it
/// is (an empty claim takes the identity's id).
std::optional<std::string> claimed_operator_refusal(const OperatorIdentity& who, std::string_view claimed);

/// True if `host` is a loopback IP address (127.0.0.0/8, ::1) or "localhost".
bool is_loopback_host(std::string_view host);
/// Why the bridge may not listen on `host` for `endpoint_key` (e.g. "hmi.foxglove.host"):
/// anything but loopback needs authentication.
std::optional<std::string> exposure_refusal(std::string_view endpoint_key, std::string_view host, bool auth_enabled);

}  // namespace usar::bridge
