#pragma once

#include <cstddef>
#include <cstdint>
#include <optional>
#include <vector>

#include "recorder/core/frames.h"

namespace usar::recorder {

/// Gives every recorded sample its time in sim time: the newest sim time the clock topic
/// (rt/usar/clock) announced when the sample arrived, never decreasing. Samples that arrive
/// before the first clock sample are held and stamped with the first clock's time (they came
/// no later than it); if no clock comes before `max_pending` samples are held, or by finish(),
/// they are stamped 0 (the sim's start). Not thread-safe: one caller at a time.
class SimStamper {
 public:
  explicit SimStamper(std::size_t max_pending = 100000) : max_pending_(max_pending) {}

  /// A clock sample said the sim is at `sim_ns`; returns the held samples, now stamped.
  std::vector<Sample> on_clock(std::uint64_t sim_ns);
  /// Stamps `s` (log and publish time), or holds it until the first clock; returns what may be written now.
  std::vector<Sample> on_sample(Sample s);
  /// The end of the recording: every held sample, stamped 0.
  std::vector<Sample> finish();
  /// The sim time samples get now, if a clock sample came.
  std::optional<std::uint64_t> now() const { return now_; }

 private:
  std::vector<Sample> release(std::uint64_t t);

  std::size_t max_pending_;
  std::optional<std::uint64_t> now_;
  std::vector<Sample> pending_;
};

}  // namespace usar::recorder
