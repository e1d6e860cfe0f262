#pragma once

#include <cstdint>

namespace usar {

/// Simulation time in nanoseconds since the start of the run. All components
/// reason in sim time (never wall time) so lockstep and real time share one code path.
struct SimTime {
  std::int64_t ns = 0;

  static constexpr SimTime from_seconds(double s) { return SimTime{static_cast<std::int64_t>(s * 1e9 + (s >= 0 ? 0.5 : -0.5))}; }
  static constexpr SimTime from_ms(std::int64_t ms) { return SimTime{ms * 1000000}; }
  constexpr double seconds() const { return static_cast<double>(ns) * 1e-9; }

  friend constexpr bool operator==(SimTime a, SimTime b) { return a.ns == b.ns; }
  friend constexpr bool operator!=(SimTime a, SimTime b) { return a.ns != b.ns; }
  friend constexpr bool operator<(SimTime a, SimTime b) { return a.ns < b.ns; }
  friend constexpr bool operator<=(SimTime a, SimTime b) { return a.ns <= b.ns; }
  friend constexpr bool operator>(SimTime a, SimTime b) { return a.ns > b.ns; }
  friend constexpr bool operator>=(SimTime a, SimTime b) { return a.ns >= b.ns; }
  friend constexpr SimTime operator+(SimTime a, SimTime b) { return {a.ns + b.ns}; }
  friend constexpr SimTime operator-(SimTime a, SimTime b) { return {a.ns - b.ns}; }
};

/// Index of a perception cycle; tick k starts at sim time k * tick_period.
using Tick = std::uint64_t;

/// Sim time at which tick `k` starts, for a tick period of `tick_s` seconds.
constexpr SimTime tick_start(Tick k, double tick_s) { return SimTime::from_seconds(static_cast<double>(k) * tick_s); }
/// The tick whose start is nearest to `t` (0 for times before the run).
constexpr Tick tick_at(SimTime t, double tick_s) {
  const double k = t.seconds() / tick_s + 0.5;
  return k <= 0.0 ? 0 : static_cast<Tick>(k);
}

}  // namespace usar
