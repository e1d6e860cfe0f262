# Experiments: the same system, as fast as the processes can go, deterministic.
extends: base
description: lockstep clock for experiments (deterministic, as fast as possible)
dds:
  # Every process waits for the others at every tick, so each message's cost is
  # on the critical path. Without a heartbeat on every sample the readers no
  # longer acknowledge every sample (a message and a wake-up each); a sample
  # lost on the way is repaired within the period instead, far within
  # the lockstep timeout. About 10 % faster trials (docs/trials.md).
  heartbeat: {piggyback: false, period_s: 0.05}
qos:
  # In lockstep nothing may be lost: a lost sensor frame would cost a timeout.
  sensor: {reliability: reliable, history: 1}
sim:
  clock:
    mode: lockstep
    lockstep_timeout_s: 2.0
