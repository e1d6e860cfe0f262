#include "bench/fleet/core/stream_figures.h"

namespace usar::bench::fleet {

StreamFigures stream_figures(std::uint64_t samples, std::uint64_t bytes, double seconds, double tick_s,
                             const StreamEndpoints& ends) {
  StreamFigures f;
  if (seconds <= 0 || tick_s <= 0) return f;
  f.samples_per_s = static_cast<double>(samples) / seconds;
  f.bytes_per_sample = samples == 0 ? 0.0 : static_cast<double>(bytes) / static_cast<double>(samples);
  f.samples_per_tick = f.samples_per_s * tick_s;
  const int reach = ends.readers + (ends.filtered_readers > 0 ? 1 : 0);
  f.deliveries_per_tick = f.samples_per_tick * reach;
  f.delivered_bytes_per_s = static_cast<double>(bytes) / seconds * reach;
  return f;
}

}  // namespace usar::bench::fleet
