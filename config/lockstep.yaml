# Experiments: the same system, as fast as the processes can go, deterministic.
extends: base
description: lockstep clock for experiments (deterministic, as fast as possible)
qos:
  # In lockstep nothing may be lost: a lost sensor frame would cost a timeout.
  sensor: {reliability: reliable, history: 1}
sim:
  clock:
    mode: lockstep
    lockstep_timeout_s: 2.0
