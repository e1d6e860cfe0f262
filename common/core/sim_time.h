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

}  // namespace usar
