#pragma once

#include <cstddef>
#include <map>
#include <optional>
#include <set>
#include <string>
#include <vector>

namespace usar {

/// A remote participant whose DDS Security handshake has not ended: discovered `waited_s` ago,
/// neither authenticated nor refused since.
struct HandshakeStall {
  std::string peer;  ///< its GUID prefix
  std::string name;  ///< its participant name
  double waited_s = 0.0;
};

/// Which remote participants a DDS participant discovered, authenticated or refused, and whether a
/// handshake has stalled (Fast DDS 2.9.1 sometimes never completes one: docs/security.md, "A
/// handshake that never completes"). Only peers that announced an identity (`secure`) can stall:
/// a participant without DDS Security is never authenticated and is no stall. Times are seconds
/// on any one monotonic clock. Not thread-safe: the DDS adapter (common/dds/peer_authentication.h)
/// locks around it.
class HandshakeWatch {
 public:
  /// A participant announced itself at `now_s` (again: keeps the first time).
  void discovered(const std::string& peer, const std::string& name, bool secure, double now_s);
  /// Its handshake ended: authenticated (true) or refused (false).
  void ended(const std::string& peer, bool authenticated);
  /// It left (lease expired or it said goodbye); a later discovery starts afresh.
  void removed(const std::string& peer);

  /// How many participants are authenticated now.
  std::size_t authenticated() const;
  /// The names of the participants discovered and not (yet) authenticated, quoted and sorted.
  std::vector<std::string> not_authenticated() const;
  /// Stalls with `peer` (a GUID prefix) are ignored from now on: the launcher restarted this
  /// service for them as often as it allows (launch.restart.max_handshake_restarts, per peer).
  void ignore(const std::string& peer);
  /// The secure peer waiting longest for its handshake, if it has waited at least `timeout_s` (> 0);
  /// ignored peers are left out.
  std::optional<HandshakeStall> stalled(double now_s, double timeout_s) const;
  /// The ignored peers that have waited at least `timeout_s` and were not returned before: each
  /// once per discovery, to be said in the log (oldest first).
  std::vector<HandshakeStall> take_ignored_stalls(double now_s, double timeout_s);

 private:
  enum class State { kPending, kAuthenticated, kRefused };
  struct Peer {
    std::string name;
    bool secure = false;
    double since_s = 0.0;
    State state = State::kPending;
    bool said = false;  ///< an ignored stall: returned by take_ignored_stalls
  };
  std::map<std::string, Peer> peers_;  // GUID prefix -> peer
  std::set<std::string> ignored_;      // GUID prefixes
};

}  // namespace usar
