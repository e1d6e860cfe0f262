# Experiments: the same system, as fast as the processes can go, deterministic.
extends: base
description: lockstep clock for experiments (deterministic, as fast as possible)
dds:
  # Every process waits for the others at every tick, so each message's cost is
  # on the critical path. The per-tick streams (sensor, command, state) send no
  # heartbeat with every sample, so readers no longer acknowledge every sample
  # (a message and a wake-up each); a sample lost on the way is repaired within
  # this period instead, far within the lockstep timeout (docs/trials.md). The
  # other roles keep them: they are rare, and a reader that joins late starts at
  # once instead of at the next periodic heartbeat.
  heartbeat: {period_s: 0.05}
  # The sim waits for a peer as long as its writers are matched (common/lockstep/peer_wait.h), so
  # a participant is dropped only after this much silence: far longer than a loaded machine or a
  # stopped process (SIGSTOP) keeps one quiet. Under usar_launch a dead controller is known at once.
  discovery: {lease_s: 30.0}
qos:
  # In lockstep nothing may be lost: a lost sensor frame would cost a timeout.
  sensor: {reliability: reliable, history: 1, heartbeat_piggyback: false}
  command: {heartbeat_piggyback: false}
  state: {heartbeat_piggyback: false}
sim:
  clock:
    mode: lockstep
    lockstep_timeout_s: 2.0   # for a peer that is gone; a live one is waited for
    lockstep_wedged_s: 120.0  # a live peer silent this long: the sim stops, "lockstep wedged"
controller:
  publish:
    # Each controller process writes its robots' victim candidates of a tick in one sample
    # (rt/usar/victim_candidates/batch), which the bridge and the intervention service decode to
    # the same per-robot lists in the same order: fewer deliveries per tick (docs/performance.md,
    # "The batch: the controllers' victim candidates").
    candidates: batch
