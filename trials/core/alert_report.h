#pragma once

#include <cstddef>
#include <string>

#include "common/core/sim_time.h"
#include "trials/core/alert_score.h"

namespace usar::trials {

/// The first line of usar_alert_score's report: the kind scored, over how much
/// sim time (`observed`) and how many robots, and whether a random driver drove them.
std::string alert_report_header(const std::string& kind, SimTime observed, std::size_t robots, bool random_driver);

/// One recogniser's part of the report: its figures, every missed and late
/// episode and every false alarm (for people), then one machine-readable line
/// "SCORE recogniser=... episodes=... detected=... timely=... alerts=... true=...".
std::string alert_report(const std::string& recogniser, const Score& s, const ScoreConfig& sc);

}  // namespace usar::trials
