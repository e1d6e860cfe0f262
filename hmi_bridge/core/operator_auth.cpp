#include "hmi_bridge/core/operator_auth.h"

#include <arpa/inet.h>
#include <openssl/crypto.h>
#include <openssl/evp.h>
#include <openssl/rand.h>
#include <openssl/sha.h>

#include <cctype>
#include <cstring>
#include <set>
#include <stdexcept>

namespace usar::bridge {
namespace {

std::string_view trim(std::string_view s) {
  while (!s.empty() && (s.front() == ' ' || s.front() == '\t')) s.remove_prefix(1);
  while (!s.empty() && (s.back() == ' ' || s.back() == '\t')) s.remove_suffix(1);
  return s;
}

int hex_value(char c) {
  if (c >= '0' && c <= '9') return c - '0';
  if (c >= 'a' && c <= 'f') return c - 'a' + 10;
  if (c >= 'A' && c <= 'F') return c - 'A' + 10;
  return -1;
}

bool iequals(std::string_view a, std::string_view b) {
  if (a.size() != b.size()) return false;
  for (std::size_t i = 0; i < a.size(); ++i)
    if (std::tolower(static_cast<unsigned char>(a[i])) != std::tolower(static_cast<unsigned char>(b[i]))) return false;
  return true;
}

/// "http://host:port" (or https) -> "host:port"; the scheme's default port is left implicit as browsers do.
std::string_view origin_authority(std::string_view origin) {
  const auto sep = origin.find("://");
  if (sep == std::string_view::npos) return {};
  std::string_view rest = origin.substr(sep + 3);
  return rest.substr(0, rest.find('/'));
}

}  // namespace

TokenDigest token_digest(std::string_view token) {
  TokenDigest d{};
  SHA256(reinterpret_cast<const unsigned char*>(token.data()), token.size(), d.data());
  return d;
}

std::optional<TokenDigest> parse_token_digest(std::string_view text) {
  const std::string_view hex = text;
  TokenDigest d{};
  if (hex.size() != 2 * d.size()) return std::nullopt;
  for (std::size_t i = 0; i < d.size(); ++i) {
    const int hi = hex_value(hex[2 * i]);
    const int lo = hex_value(hex[2 * i + 1]);
    if (hi < 0 || lo < 0) return std::nullopt;
    d[i] = static_cast<unsigned char>(hi * 16 + lo);
  }
  return d;
}

std::string format_token_digest(const TokenDigest& d) {
  static constexpr char kHex[] = "0123456789abcdef";
  std::string out;
  for (unsigned char b : d) {
    out += kHex[b >> 4];
    out += kHex[b & 0xf];
  }
  return out;
}

std::string generate_token() {
  unsigned char raw[32];
  if (RAND_bytes(raw, sizeof raw) != 1) throw std::runtime_error("OpenSSL RAND_bytes failed: no token generated");
  unsigned char b64[64];
  const int n = EVP_EncodeBlock(b64, raw, sizeof raw);
  OPENSSL_cleanse(raw, sizeof raw);
  std::string out;
  for (int i = 0; i < n; ++i) {
    const char c = static_cast<char>(b64[i]);
    if (c == '=') break;
    out += c == '+' ? '-' : c == '/' ? '_' : c;
  }
  return out;
}

std::optional<std::string> invalid_operator_id(std::string_view id) {
  if (id.empty() || id.size() > 64) return "an operator id has 1 to 64 characters";
  for (char c : id) {
    const bool ok = (c >= 'a' && c <= 'z') || (c >= 'A' && c <= 'Z') || (c >= '0' && c <= '9') || c == '_' ||
                    c == '.' || c == '-';
    if (!ok) return "an operator id is made of A-Z a-z 0-9 _ . - only";
  }
  return std::nullopt;
}

Authenticator::Authenticator(std::map<std::string, TokenDigest> digests) : digests_(std::move(digests)) {
  std::set<TokenDigest> seen;
  for (const auto& [id, d] : digests_) {
    if (auto why = invalid_operator_id(id)) throw std::invalid_argument("operator '" + id + "': " + *why);
    if (!seen.insert(d).second)
      throw std::invalid_argument("operator '" + id + "' has the same token as another operator; give each its own");
  }
}

AuthResult Authenticator::authenticate(std::optional<std::string_view> token) const {
  if (!token || token->empty())
    return AuthRefusal{"authentication required: send 'Authorization: Bearer <token>' or log in at /login.html"};
  if (token->size() > kMaxTokenBytes) return AuthRefusal{"token not accepted"};
  const TokenDigest presented = token_digest(*token);
  const std::string* found = nullptr;
  for (const auto& [id, d] : digests_)  // every operator, found or not: the time does not depend on which
    if (CRYPTO_memcmp(presented.data(), d.data(), d.size()) == 0) found = &id;
  if (found == nullptr) return AuthRefusal{"token not accepted"};
  return OperatorIdentity{*found};
}

std::optional<std::string_view> cookie_value(std::string_view header, std::string_view name) {
  std::size_t pos = 0;
  while (pos <= header.size()) {
    std::size_t end = header.find(';', pos);
    if (end == std::string_view::npos) end = header.size();
    const std::string_view pair = trim(header.substr(pos, end - pos));
    const auto eq = pair.find('=');
    if (eq != std::string_view::npos && trim(pair.substr(0, eq)) == name) {
      std::string_view v = trim(pair.substr(eq + 1));
      if (v.size() >= 2 && v.front() == '"' && v.back() == '"') v = v.substr(1, v.size() - 2);
      return v;
    }
    pos = end + 1;
  }
  return std::nullopt;
}

std::variant<std::optional<std::string>, AuthRefusal> presented_token(const RequestCredentials& r) {
  const std::string_view auth = trim(r.authorization);
  if (!auth.empty()) {
    const auto sp = auth.find(' ');
    if (sp == std::string_view::npos || !iequals(auth.substr(0, sp), "bearer"))
      return AuthRefusal{"the Authorization header must be 'Bearer <token>'"};
    return std::optional<std::string>(std::string(trim(auth.substr(sp + 1))));
  }
  const auto cookie = cookie_value(r.cookie, kSessionCookie);
  if (!cookie) return std::optional<std::string>();
  if (r.websocket && (r.origin.empty() || origin_authority(r.origin) != r.host))
    return AuthRefusal{"the console's session cookie is accepted only from the console's own page (Origin '" +
                       std::string(r.origin.substr(0, 100)) + "' is not this server); other clients send "
                       "'Authorization: Bearer <token>'"};
  return std::optional<std::string>(std::string(*cookie));
}

AuthResult authenticate_request(const Authenticator& auth, const RequestCredentials& r) {
  auto token = presented_token(r);
  if (auto* refused = std::get_if<AuthRefusal>(&token)) return *refused;
  const auto& t = std::get<std::optional<std::string>>(token);
  return t ? auth.authenticate(std::string_view(*t)) : auth.authenticate(std::nullopt);
}

std::optional<std::string> claimed_operator_refusal(const OperatorIdentity& who, std::string_view claimed) {
  if (claimed.empty() || claimed == who.operator_id) return std::nullopt;
  return "message claims operator_id '" + std::string(claimed.substr(0, 64)) + "' but this connection is "
         "authenticated as '" + who.operator_id + "': refused (leave operator_id empty or send your own)";
}

bool is_loopback_host(std::string_view host) {
  if (host == "localhost") return true;
  const std::string h(host);
  in_addr v4{};
  if (inet_pton(AF_INET, h.c_str(), &v4) == 1) return (ntohl(v4.s_addr) >> 24) == 127;
  in6_addr v6{};
  if (inet_pton(AF_INET6, h.c_str(), &v6) == 1) {
    static const in6_addr kLoop = IN6ADDR_LOOPBACK_INIT;
    return std::memcmp(&v6, &kLoop, sizeof v6) == 0;
  }
  return false;
}

std::optional<std::string> exposure_refusal(std::string_view endpoint_key, std::string_view host, bool auth_enabled) {
  if (auth_enabled || is_loopback_host(host)) return std::nullopt;
  return std::string(endpoint_key) + ": '" + std::string(host) + "' is not a loopback address, and operators are "
         "not authenticated: set hmi.auth.tokens_file (docs/security.md#operators-at-the-bridge), or listen on 127.0.0.1";
}

}  // namespace usar::bridge
