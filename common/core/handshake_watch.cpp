#include "common/core/handshake_watch.h"

#include <algorithm>

namespace usar {

void HandshakeWatch::discovered(const std::string& peer, const std::string& name, bool secure, double now_s) {
  auto [it, fresh] = peers_.try_emplace(peer);
  Peer& p = it->second;
  if (fresh) p.since_s = now_s;
  if (p.name.empty()) {  // also a peer whose authentication callback came first
    p.name = name;
    p.secure = secure;
  }
}

void HandshakeWatch::ended(const std::string& peer, bool authenticated) {
  // The authentication callback can come before the discovery callback names the peer.
  Peer& p = peers_[peer];
  p.state = authenticated ? State::kAuthenticated : State::kRefused;
}

void HandshakeWatch::removed(const std::string& peer) { peers_.erase(peer); }

std::size_t HandshakeWatch::authenticated() const {
  return static_cast<std::size_t>(
      std::count_if(peers_.begin(), peers_.end(), [](const auto& p) { return p.second.state == State::kAuthenticated; }));
}

std::vector<std::string> HandshakeWatch::not_authenticated() const {
  std::vector<std::string> out;
  for (const auto& [peer, p] : peers_)
    if (p.state != State::kAuthenticated && !p.name.empty()) out.push_back("'" + p.name + "'");
  std::sort(out.begin(), out.end());
  return out;
}

void HandshakeWatch::ignore(const std::string& peer) { ignored_.insert(peer); }

std::optional<HandshakeStall> HandshakeWatch::stalled(double now_s, double timeout_s) const {
  std::optional<HandshakeStall> oldest;
  for (const auto& [peer, p] : peers_) {
    if (!p.secure || p.state != State::kPending || ignored_.count(peer)) continue;
    const double waited = now_s - p.since_s;
    if (waited >= timeout_s && (!oldest || waited > oldest->waited_s)) oldest = HandshakeStall{peer, p.name, waited};
  }
  return oldest;
}

std::vector<HandshakeStall> HandshakeWatch::take_ignored_stalls(double now_s, double timeout_s) {
  std::vector<HandshakeStall> out;
  for (auto& [peer, p] : peers_) {
    if (!p.secure || p.state != State::kPending || p.said || !ignored_.count(peer)) continue;
    const double waited = now_s - p.since_s;
    if (waited < timeout_s) continue;
    p.said = true;
    out.push_back(HandshakeStall{peer, p.name, waited});
  }
  std::sort(out.begin(), out.end(), [](const auto& a, const auto& b) { return a.waited_s > b.waited_s; });
  return out;
}

}  // namespace usar
