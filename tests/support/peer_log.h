#pragma once

#include <fastdds/dds/domain/DomainParticipant.hpp>
#include <fastdds/dds/domain/DomainParticipantListener.hpp>

#include <chrono>
#include <functional>
#include <map>
#include <mutex>
#include <sstream>
#include <string>
#include <utility>

#include "common/dds/participant.h"

namespace usar::testing {

// What one participant saw of the others (discovery, authentication), with the time since it
// was attached, for failure messages: a test that got no reply says whom it never authenticated.
// Attached after the participant was created, it can miss a discovery that came first (the
// services answer a new participant's first announcement at once); the authentication of a
// peer always comes later (docs/security.md, "Open: secure participants that never converge").
class PeerLog : public eprosima::fastdds::dds::DomainParticipantListener {
 public:
  /// `on_line` (optional) gets each line as it comes (from Fast DDS's threads).
  explicit PeerLog(dds::Participant& p, std::function<void(const std::string&)> on_line = {})
      : participant_(p), start_(std::chrono::steady_clock::now()), on_line_(std::move(on_line)) {
    // No status in the mask: with DATA_ON_READERS here this listener would take every sample
    // before the readers' own listeners (the DDS precedence rule); discovery and authentication
    // callbacks come regardless of the mask.
    participant_.native()->set_listener(this, eprosima::fastdds::dds::StatusMask::none());
  }
  ~PeerLog() override { participant_.native()->set_listener(nullptr); }
  PeerLog(const PeerLog&) = delete;
  PeerLog& operator=(const PeerLog&) = delete;

  void on_participant_discovery(eprosima::fastdds::dds::DomainParticipant*,
                                eprosima::fastrtps::rtps::ParticipantDiscoveryInfo&& info) override {
    using S = eprosima::fastrtps::rtps::ParticipantDiscoveryInfo;
    const char* what = info.status == S::DISCOVERED_PARTICIPANT    ? "discovered"
                       : info.status == S::CHANGED_QOS_PARTICIPANT ? "changed"
                       : info.status == S::REMOVED_PARTICIPANT     ? "removed"
                                                                   : "dropped";
    std::ostringstream guid;
    guid << info.info.m_guid.guidPrefix;
    std::lock_guard<std::mutex> l(mutex_);
    names_[guid.str()] = info.info.m_participantName.to_string();
    add_locked(std::string(what) + " '" + info.info.m_participantName.to_string() + "' " + guid.str());
  }
  void onParticipantAuthentication(eprosima::fastdds::dds::DomainParticipant*,
                                   eprosima::fastrtps::rtps::ParticipantAuthenticationInfo&& info) override {
    std::ostringstream guid;
    guid << info.guid.guidPrefix;
    std::lock_guard<std::mutex> l(mutex_);
    const auto name = names_.find(guid.str());
    add_locked(std::string(info.status == info.AUTHORIZED_PARTICIPANT ? "authenticated" : "refused") + " '" +
               (name == names_.end() ? std::string("?") : name->second) + "' " + guid.str());
  }
  std::string str() const {
    std::ostringstream guid;
    guid << participant_.native()->guid().guidPrefix;
    std::lock_guard<std::mutex> l(mutex_);
    return "peers of " + participant_.native()->get_qos().name().to_string() + " " + guid.str() + ":\n" + lines_;
  }

 private:
  void add_locked(const std::string& line) {
    const auto t = std::chrono::duration<double>(std::chrono::steady_clock::now() - start_).count();
    std::ostringstream out;
    out.setf(std::ios::fixed);
    out.precision(2);
    out << "  +" << t << " s " << line << "\n";
    lines_ += out.str();
    if (on_line_) on_line_(line);
  }
  dds::Participant& participant_;
  const std::chrono::steady_clock::time_point start_;
  const std::function<void(const std::string&)> on_line_;
  mutable std::mutex mutex_;
  std::map<std::string, std::string> names_;
  std::string lines_;
};

}  // namespace usar::testing
