#include "common/dds/peer_authentication.h"

#include <fastdds/dds/domain/DomainParticipant.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <sstream>

#include "common/core/log.h"

namespace usar::dds {

namespace {

template <class Guid>
std::string prefix_of(const Guid& g) {
  std::ostringstream o;
  o << g.guidPrefix;
  return o.str();
}

}  // namespace

std::string handshake_stall_message(const std::string& self, const HandshakeStall& s) {
  char waited[32];
  std::snprintf(waited, sizeof waited, "%.1f", s.waited_s);
  return "DDS Security: the handshake of '" + self + "' with '" + s.name + "' (" + s.peer + ") has not ended " +
         waited + " s after its discovery (neither authenticated nor refused: the Fast DDS 2.9.1 handshake stall, "
         "docs/security.md \"A handshake that never completes\")";
}

std::pair<std::string, std::string> take_handshake_report(const std::string& path) {
  if (path.empty()) return {};
  std::string line;
  {
    std::ifstream in(path);
    if (!in || !std::getline(in, line)) return {};
  }
  std::error_code ec;
  std::filesystem::remove(path, ec);
  const auto tab = line.find('\t');
  if (tab == std::string::npos || tab == 0) return {};
  return {line.substr(0, tab), line.substr(tab + 1)};
}

namespace {

// Written whole or not at all (a new file renamed over the old), so the launcher never reads half a line.
void write_report(const std::string& path, const HandshakeStall& s) {
  const std::string tmp = path + ".tmp";
  {
    std::ofstream out(tmp, std::ios::trunc);
    out << s.peer << '\t' << s.name << '\n';
    if (!out) {
      log::warn("dds") << "could not write the handshake report '" << path << "'";
      return;
    }
  }
  std::error_code ec;
  std::filesystem::rename(tmp, path, ec);
  if (ec) log::warn("dds") << "could not write the handshake report '" << path << "': " << ec.message();
}

}  // namespace

PeerAuthentication::PeerAuthentication(const SecurityConfig& security) : PeerAuthentication(security, {}, {}) {}

PeerAuthentication::PeerAuthentication(const SecurityConfig& security, std::string self, OnStall on_stall)
    : secure_(security.enabled()),
      self_(std::move(self)),
      stall_timeout_s_(security.handshake_timeout_s),
      report_(security.handshake_report),
      on_stall_(std::move(on_stall)) {
  if (!secure_) return;  // without DDS Security there is no handshake to watch
  for (const auto& peer : security.handshake_ignore) watch_.ignore(peer);
  if (stall_timeout_s_ > 0.0 && on_stall_) thread_ = std::thread([this] { watch_loop(); });
}

// The participant, created with this listener, was deleted before (declared after it): no
// callback is running or will come.
PeerAuthentication::~PeerAuthentication() {
  {
    std::lock_guard<std::mutex> l(mutex_);
    stopping_ = true;
  }
  wake_.notify_all();
  if (thread_.joinable()) thread_.join();
}

double PeerAuthentication::now_s() const {
  return std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
}

void PeerAuthentication::on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                                  eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) {
  using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
  const std::string peer = prefix_of(info.info.m_guid);
  std::lock_guard<std::mutex> l(mutex_);
  if (info.status == S::DISCOVERED_PARTICIPANT || info.status == S::CHANGED_QOS_PARTICIPANT) {
    // A participant with DDS Security announces its identity token (PKI-DH); one without has none
    // and is never authenticated, which is no stall.
    const bool secure = !info.info.identity_token_.class_id().empty();
    watch_.discovered(peer, info.info.m_participantName.to_string(), secure, now_s());
  } else {
    watch_.removed(peer);
  }
}

void PeerAuthentication::onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                                     eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) {
  std::lock_guard<std::mutex> l(mutex_);
  watch_.ended(prefix_of(info.guid), info.status == info.AUTHORIZED_PARTICIPANT);
}

std::size_t PeerAuthentication::authenticated() const {
  std::lock_guard<std::mutex> l(mutex_);
  return watch_.authenticated();
}

std::vector<std::string> PeerAuthentication::not_authenticated() const {
  std::lock_guard<std::mutex> l(mutex_);
  return watch_.not_authenticated();
}

void PeerAuthentication::watch_loop() {
  std::unique_lock<std::mutex> l(mutex_);
  while (!stopping_) {
    wake_.wait_for(l, std::chrono::milliseconds(500));
    if (stopping_) return;
    const double now = now_s();
    for (const auto& s : watch_.take_ignored_stalls(now, stall_timeout_s_))
      log::warn("dds") << handshake_stall_message(self_, s)
                       << "; ignored: the launcher restarted this service for that peer as often as "
                          "launch.restart.max_handshake_restarts allows";
    if (const auto s = watch_.stalled(now, stall_timeout_s_)) {
      const std::string why = handshake_stall_message(self_, *s);
      if (!report_.empty()) write_report(report_, *s);
      l.unlock();
      on_stall_(why);
      return;  // once: the service restarts (or logs) and this watch has done its part
    }
  }
}

}  // namespace usar::dds
