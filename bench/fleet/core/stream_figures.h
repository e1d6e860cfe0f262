#pragma once

#include <cstdint>
#include <string>

namespace usar::bench::fleet {

/// Who writes and reads one topic, as discovery announced it (the bench's own endpoints left out).
struct StreamEndpoints {
  int writers = 0;
  int readers = 0;           ///< readers that receive every sample
  int filtered_readers = 0;  ///< readers behind a content filter (the controllers' key filter: each sample
                             ///< reaches one of them, the one hosting its robot)
};

/// One stream's cost per tick, from the samples one passive reader received over `seconds`.
struct StreamFigures {
  double samples_per_s = 0;
  double bytes_per_sample = 0;
  double samples_per_tick = 0;
  double deliveries_per_tick = 0;  ///< samples per tick x the readers each reaches
  double delivered_bytes_per_s = 0;
};

/// The figures of a stream that carried `samples` samples of `bytes` serialized bytes in all over
/// `seconds` (> 0) of wall time, at `tick_s` seconds of wall time per tick (> 0). A sample reaches
/// every unfiltered reader, and one filtered reader if there are any (key filters partition the
/// robots among the controllers).
StreamFigures stream_figures(std::uint64_t samples, std::uint64_t bytes, double seconds, double tick_s,
                             const StreamEndpoints& ends);

}  // namespace usar::bench::fleet
