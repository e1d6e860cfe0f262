#pragma once

#include <cstdint>

namespace usar::trials {

/// What the simulated operator did in a trial, written at its exit as
/// operator_stats.yaml (usar_operator --stats FILE) and read by the runner.
struct OperatorStats {
  std::uint64_t commands = 0;          ///< commands sent
  std::uint64_t accepted = 0;          ///< replies that accepted one
  std::uint64_t rejected = 0;          ///< replies that rejected one
  std::uint64_t incomplete_views = 0;  ///< lockstep decision ticks decided on an incomplete view
  std::uint64_t unanswered = 0;        ///< lockstep commands without a reply in time
};

}  // namespace usar::trials
