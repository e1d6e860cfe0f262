#pragma once

// The lockstep protocol (sim.clock.mode: lockstep), in one place: docs/architecture.md, "The
// lockstep protocol", draws one tick. The sim advances tick k+1 only once every robot's command
// for tick k arrived (Barrier) and, at the operators' decision ticks, every operator reported k
// ready (OperatorGate; sim.clock.lockstep_operators). Both wait for a live peer as long as it
// takes and time out (counted) only on one that is gone (PeerWait, PeerLiveness: peer_wait.h), so
// the ticks do not depend on the machine's load; a live peer silent for sim.clock.lockstep_wedged_s
// stops the run with a named error.
// Everything that crosses the barrier asynchronously is made tick-ordered, so trials are
// reproducible run for run (trials_reproducible_test):
// - the bridge merges victim candidates in (tick, robot) order (TickOrdered), stamps each
//   registry record with its tick and publishes how far it has decided (Progress,
//   rt/usar/victim_registry/progress);
// - the controllers apply a registry record kRegistryDelayTicks after that tick (TickDelay),
//   waiting before a tick until the bridge's progress covers it (ProgressGate);
// - the intervention service takes its inputs tick by tick in one order (TickSequencer) and
//   publishes how far its alerts are decided (rt/usar/alerts/progress);
// - the simulated operator decides at its decision ticks on a view complete through them
//   (ViewCompleteness), then reports the tick ready (rt/usar/lockstep/ready);
// - the trials' recorder takes ground truth in whole ticks (WholeTicks).
// Each lockstep stream's QoS (durable, history) is declared once, in the topic table
// (common/dds/topics.h, TopicInfo::lockstep), and applied to its writers and readers alike.
// The DDS plumbing the nodes share is common/lockstep/node/: the progress and ready topics, the
// sim's waiting on live peers (LiveBarrier: its liveness sources, Barrier, OperatorGate and wait
// loop, called once a tick) and the intervention service's release rule (LiveRelease).

#include <algorithm>

#include "common/core/sim_time.h"

namespace usar::lockstep {

/// The shared victim registry applies this many ticks after the tick the bridge decided each
/// entry at (1 s of sim time at 10 Hz), not on arrival, so every run of a trial sees it at the
/// same tick; the controllers (and the intervention service) wait for the bridge's decisions up
/// to then. controller.publish.candidates_every_ticks may not exceed it.
inline constexpr Tick kRegistryDelayTicks = 10;

/// How long (wall seconds) the start waits for tick 0 to be answered by every controller and
/// reported ready by every operator, for a run whose ticks time out after `lockstep_timeout_s`
/// (sim.clock.lockstep_timeout_s): the processes are still coming up, so far longer than a tick.
inline double start_timeout_s(double lockstep_timeout_s) { return std::max(20.0, 10 * lockstep_timeout_s); }

}  // namespace usar::lockstep
