#pragma once

#include <chrono>
#include <cstdint>

namespace usar::bridge {

/// The bridge's periodic work runs every kPeriodicStepS: of wall time, or in lockstep of sim
/// time (the fleet, map and interaction cadences are the console's, in sim seconds).
inline constexpr double kPeriodicStepS = 0.05;
inline constexpr double kPeriodicRateHz = 20.0;  ///< 1 / kPeriodicStepS

/// What one iteration of the periodic work publishes (iteration 1 is the first, 50 ms in).
struct PeriodicWork {
  bool fleet = false;         ///< fleet state, at hmi.fleet_rate_hz (at most 20 Hz)
  bool interactions = false;  ///< interaction counts if they changed (2 Hz; not in lockstep, where replies carry them)
  bool scene = false;         ///< the Foxglove scene (5 Hz)
  bool tf = false;            ///< the Foxglove frame transforms (10 Hz)
  bool time = false;          ///< a Foxglove Time frame (10 Hz)
  bool merged_map = false;    ///< the merged map's changes (5 Hz)
  bool map_image = false;     ///< the Foxglove grid and rt/map (1 Hz; only with merged_map)
};

/// The work due at `iteration` with fleet state at `fleet_rate_hz` (> 0).
PeriodicWork periodic_work(std::uint64_t iteration, double fleet_rate_hz);

/// Lockstep: the iterations to run now, (`from`, `to`], when `done` ran and the sim is at
/// `sim_s` seconds. Catches up at most 1 s of sim time at once (a long pause must not replay
/// minutes; the sim may publish its clock only every few ticks).
struct IterationRange {
  std::uint64_t from = 0;
  std::uint64_t to = 0;
};
IterationRange lockstep_iterations(double sim_s, std::uint64_t done);

/// One pass of the bridge's periodic loop, which wakes at least every kPeriodicStepS of wall time
/// (lockstep: also at each sim clock sample): the iterations of periodic work due. Forwarded
/// commands' reply deadlines are not part of it: they are in wall time in both modes
/// (hmi.reply_timeout_s; in lockstep a live recipient's wait, sim.clock.lockstep_wedged_s, as the
/// sim's barrier waits for a live peer), so the loop checks them on every pass, also while a
/// lockstep sim is held at a tick and no iteration is due (a command to a dead controller is
/// answered within the timeout and one pass, even if the sim waits on that very controller;
/// docs/operator-api.md, "Replies in lockstep").
struct PeriodicPass {
  IterationRange iterations;  ///< run (`from`, `to`]: paced by sim time in lockstep, one per pass otherwise
};
/// The pass after `done` iterations ran; `sim_paced` (lockstep): with the sim at `sim_s` seconds.
PeriodicPass periodic_pass(bool sim_paced, double sim_s, std::uint64_t done);

/// True if a full merged-map snapshot (for late joiners) is due, `since_last` after the last one.
bool full_snapshot_due(std::chrono::steady_clock::duration since_last, double snapshot_period_s);

/// True if the `count`th release of victim candidates without every robot is worth a warning
/// (the first, then every 100th).
bool report_stale_release(std::uint64_t count);

}  // namespace usar::bridge
