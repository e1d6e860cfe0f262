#pragma once

#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <chrono>
#include <condition_variable>
#include <cstddef>
#include <functional>
#include <mutex>
#include <string>
#include <thread>
#include <utility>
#include <vector>

#include "common/core/dds_config.h"
#include "common/core/handshake_watch.h"

namespace usar::dds {

/// Which participants a participant discovered and authenticated under DDS Security
/// (HandshakeWatch), as the participant's listener, given to it at its creation
/// (`Participant(..., peers.listener())`): a peer that answers the new participant's first
/// announcement at once (every peer does) is discovered before create_participant returns, and a
/// listener attached after it would miss that discovery for good (the peer's later announcements
/// are no discovery), so a handshake with it that never ends would never be seen as a stall
/// (docs/security.md, "A peer that never answers its handshake"). No status in its mask: the
/// readers' own listeners keep their samples. With `stall_timeout_s` > 0 it also watches for
/// Fast DDS 2.9.1's handshake stall (docs/security.md, "A handshake that never completes"): once a
/// peer that announced an identity has been neither authenticated nor refused for that long,
/// `on_stall` is called once, from the watch's own thread, with a line that names the peer and
/// the wait. Without DDS Security (`security` not enabled) there is no listener (listener() is
/// null) and it reports nothing. Declare it before its participant: it must outlive it.
///
/// From `security` (set by the launcher per process): `handshake_timeout_s` is the stall timeout;
/// the stalls of the peers in `handshake_ignore` (GUID prefixes: past the launcher's bound for
/// them) are only logged, once each; before `on_stall` the stalled peer's GUID prefix and name are
/// written to `handshake_report` (if set), for the launcher's bound per peer. `self` is the
/// participant's name, for the log.
class PeerAuthentication : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  using OnStall = std::function<void(const std::string& why)>;
  /// Only counts authentications (no stall watch).
  explicit PeerAuthentication(const SecurityConfig& security);
  PeerAuthentication(const SecurityConfig& security, std::string self, OnStall on_stall);
  ~PeerAuthentication() override;
  PeerAuthentication(const PeerAuthentication&) = delete;
  PeerAuthentication& operator=(const PeerAuthentication&) = delete;

  /// What to give the participant at its creation: this, or null without DDS Security.
  eprosima::fastdds::dds::DomainParticipantListener* listener() { return secure_ ? this : nullptr; }

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override;
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override;
  /// How many participants it has authenticated (and not lost since).
  std::size_t authenticated() const;
  /// The names of the participants discovered but not (yet) authenticated, quoted and sorted.
  std::vector<std::string> not_authenticated() const;

 private:
  double now_s() const;
  void watch_loop();

  const bool secure_;
  const std::string self_;
  const double stall_timeout_s_;
  const std::string report_;
  const OnStall on_stall_;
  const std::chrono::steady_clock::time_point start_ = std::chrono::steady_clock::now();
  mutable std::mutex mutex_;
  std::condition_variable wake_;
  bool stopping_ = false;
  HandshakeWatch watch_;
  std::thread thread_;  // last: started once everything above exists
};

/// The line a service logs before it asks to be restarted for a stalled handshake.
std::string handshake_stall_message(const std::string& self, const HandshakeStall& s);

/// The stalled peer a service wrote to its dds.security.handshake_report ("<GUID prefix>\t<name>"
/// on one line) before exiting to be restarted: {prefix, name}; {"", ""} if the file is missing or
/// not of that form. Removes the file.
std::pair<std::string, std::string> take_handshake_report(const std::string& path);

}  // namespace usar::dds
