#pragma once

#include <cstdint>
#include <optional>
#include <string>
#include <string_view>
#include <variant>

namespace usar::recorder {

// The pipe between the DDS side (C++, usar_record_dds / usar_replay_dds) and the MCAP side
// (Node, recorder/js with @mcap/core). Not a file format: MCAP is written and read only by
// @mcap/core. Each frame is [u32 length of what follows][u8 kind][body], little-endian;
// recorder/js/frames.cjs is the other end and docs/recording.md the description.

/// Start of a stream: JSON text (the IDL bundle, the profile's name).
struct Hello {
  std::string json;
};
/// A channel: one DDS topic as written by one writer (its GUID; empty in replay).
struct ChannelDef {
  std::uint32_t id = 0;
  std::string topic;
  std::string type;
  std::string writer;
};
/// One DDS sample: its CDR bytes as received (encapsulation header included).
struct Sample {
  std::uint32_t channel = 0;
  std::uint64_t sequence = 0;    ///< the writer's RTPS sequence number
  std::uint64_t log_ns = 0;      ///< sim time when it was received (ns)
  std::uint64_t publish_ns = 0;  ///< sim time when it was published (ns)
  std::string cdr;
};
/// A change that carried no data (dispose, unregister): it used up a sequence number.
struct InstanceChange {
  std::uint32_t channel = 0;
  std::uint64_t sequence = 0;
};
/// Replay: every channel is defined; start once the readers are there.
struct Go {};

using Frame = std::variant<Hello, ChannelDef, Sample, InstanceChange, Go>;

/// The bytes of one frame, ready to write to the pipe.
std::string encode(const Frame& f);

/// Decodes frames from a byte stream, fed in pieces of any size.
class FrameDecoder {
 public:
  /// Appends bytes read from the pipe.
  void feed(std::string_view bytes);
  /// The next whole frame, if one is buffered; throws std::runtime_error on a malformed frame
  /// (unknown kind, a body shorter than its fields).
  std::optional<Frame> next();
  /// Bytes buffered that do not make a whole frame yet.
  std::size_t pending() const { return buffer_.size() - pos_; }

 private:
  std::string buffer_;
  std::size_t pos_ = 0;
};

}  // namespace usar::recorder
