#pragma once

#include <cstdint>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include "common/dds/participant.h"
#include "system/profile/profile.h"

namespace usar::recorder {

/// One change a recorder's reader took: a sample (its CDR bytes as received) or a change
/// without data (dispose, unregister) that used up a sequence number.
struct Received {
  std::string_view topic;
  std::string writer;            ///< the writer's GUID, as Fast DDS prints it
  std::uint64_t sequence = 0;    ///< the writer's RTPS sequence number (0: unknown)
  const std::string* cdr = nullptr;  ///< nullptr: an instance change
  std::optional<std::uint64_t> clock_ns;  ///< a SimClock_ sample: the sim time it announces (ns)
};
using OnReceived = std::function<void(const Received&)>;

/// A reader of one topic that passes every change on as received (RAII).
class Tap {
 public:
  virtual ~Tap() = default;
  virtual int matched() const = 0;
};

/// A writer of one topic that puts recorded CDR bytes back on the wire unchanged (RAII).
class Sink {
 public:
  virtual ~Sink() = default;
  /// Publishes `cdr`; false if the bytes are not a sample of the topic's type or Fast DDS refused.
  virtual bool write(const std::string& cdr) = 0;
  virtual int matched() const = 0;
  /// Waits up to `seconds` until every matched reliable reader acknowledged what was written.
  virtual bool flush(double seconds) = 0;
};

/// A reader on `topic` (a name the topic table knows, "{robot}" expanded) with the table's QoS
/// and a history deep enough that a burst is not overwritten before it is taken;
/// `on_change` runs on Fast DDS's listener thread. Throws for unknown topics.
std::unique_ptr<Tap> make_tap(dds::Participant& p, const std::string& topic, OnReceived on_change);

/// A writer on `topic` with the table's QoS (volatile streams keep a deeper history, so a
/// replay at full speed does not overwrite what a reliable reader has not acknowledged yet).
std::unique_ptr<Sink> make_sink(dds::Participant& p, const std::string& topic);

/// Every topic of the table that `profile` can carry, "{robot}" expanded for its robots.
std::vector<std::string> all_topics(const Profile& profile);

}  // namespace usar::recorder
