#!/usr/bin/env bash
# Lockstep does not depend on the machine's load (common/lockstep/peer_wait.h): a peer the sim
# waits for that is alive but slow, here stopped outright (SIGSTOP) for 5 s, more than
# sim.clock.lockstep_timeout_s (2 s), then resumed (SIGCONT), costs no lockstep timeout and
# changes nothing in the trial: its CSV equals an undisturbed run's, byte for byte but wall_s.
# Done for the controller (an autonomous trial) and for the simulated operator (a teleoperated
# trial). The control: the same stop under sim.clock.lockstep_wedged_s: 3 fails the trial with
# the named "lockstep wedged" error, so the stop did land inside the run and the sim did wait
# for the stopped peer (the former rule gave up after 2 s and counted timeouts instead).
#   lockstep_sigstop_test.sh USAR_TRIALS OUT_DIR DOMAIN_A DOMAIN_B
set -euo pipefail
runner="$1" out="$2" domain_a="$3" domain_b="$4"
here="$(cd "$(dirname "$0")" && pwd)"
config="$(cd "$here/../../config" && pwd)"
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
stop_s=5

# study NAME SYSTEM PROFILE: a one-trial study file.
study() {
  cat > "$out/$1.yaml" <<YAML
description: "lockstep under SIGSTOP: one 10 % world, $2, 60 sim seconds, no early halt"
coverage_levels: [0.10]
worlds_per_level: 1
candidates_per_level: 3
control_systems: [$2]
robots: [3]
duration_s: 60
halt_coverage: 0.99
sample_period_s: 20
parallel: 1
trial_timeout_s: 150
operator: $here/../../trials/config/operator.yaml
profile: $3
YAML
}
# The control's profile: the thesis study's, with a wedged bound shorter than the stop.
cat > "$out/wedged_3s.yaml" <<YAML
extends: [$config/thesis_lockstep.yaml]
description: "thesis_lockstep with a 3-s wedged bound (lockstep_sigstop_test's control)"
sim:
  clock:
    lockstep_wedged_s: 3.0
YAML

# disturb RUNNER_PID RUN_DIR PROGRAM: waits for the event that the run's sim is running (its own
# log line "...; running", written once every controller answered tick 0 and every operator
# reported it ready), for as long as the runner lives (no budget to run out while the runner
# generates and rates its worlds), then SIGSTOPs the runner's child PROGRAM (its direct child:
# no pattern over every process of the machine) for $stop_s s and SIGCONTs it; writes
# RUN_DIR.stopped with the pid and the seconds from the event to the stop (milliseconds, against
# the ~4 s the trial's 600 ticks take after it; check_same checks that the stop landed inside
# the run, by the run's wall time, and the control by its "lockstep wedged").
disturb() {
  local runner_pid="$1" dir="$2" program="$3" pid="" seen
  until grep -qs "; running" "$dir"/logs/*/sim.log; do
    kill -0 "$runner_pid" 2>/dev/null || return 0  # the runner ended before its sim ran
    sleep 0.005
  done
  seen="$(date +%s.%N)"
  pid="$(pgrep -P "$runner_pid" -x "$program" | head -1 || true)"
  [ -n "$pid" ] || { echo "no $program child of the runner ($runner_pid) once its sim ran" > "$dir.nostop"; return 0; }
  kill -STOP "$pid"
  echo "$pid $(awk -v a="$seen" -v b="$(date +%s.%N)" 'BEGIN { printf "%.3f", b - a }')" > "$dir.stopping"
  sleep "$stop_s"
  kill -CONT "$pid"
  mv "$dir.stopping" "$dir.stopped"
}

# run NAME DIR DOMAIN [PROGRAM]: runs study NAME into DIR, disturbing PROGRAM if given.
run() {
  local name="$1" dir="$2" domain="$3" program="${4:-}" rc=0 runner_pid
  "$runner" --study "$out/$name.yaml" --out "$dir" --domains "$domain" --keep-logs > "$dir.log" 2>&1 &
  runner_pid=$!
  [ -n "$program" ] && disturb "$runner_pid" "$dir" "$program" &
  wait "$runner_pid" || rc=$?
  wait
  return $rc
}

check_same() {  # NAME: the undisturbed and the disturbed run of study NAME agree
  local name="$1" a b
  [ -f "$out/$name-b.stopped" ] ||
    fail "$name: the disturbed run's process was never stopped ($(cat "$out/$name-b.nostop" 2>/dev/null); see $out/$name-b.log)"
  a="$(ls "$out/$name-a"/trials/*.csv)"
  b="$(ls "$out/$name-b"/trials/*.csv)"
  grep -q 'failed=0' "$a" && grep -q 'failed=0' "$b" || fail "$name: a trial failed (see $out/$name-a.log, $out/$name-b.log)"
  grep -q 'lockstep_timeouts=0 ' "$b" || fail "$name: the stopped run counted lockstep timeouts: $(grep -o 'lockstep_timeouts=[0-9]*' "$b")"
  wall="$(grep -o ' wall_s=[0-9.]*' "$b" | cut -d= -f2)"
  awk -v w="$wall" -v s="$stop_s" 'BEGIN { exit !(w >= s) }' ||
    fail "$name: the stopped run took $wall s of wall time, less than the $stop_s-s stop: it ended before the stop"
  diff <(sed -E 's/ wall_s=[0-9.]+//' "$a") <(sed -E 's/ wall_s=[0-9.]+//' "$b") ||
    fail "$name: the run with a $stop_s-s SIGSTOP differs from the undisturbed one (above: < undisturbed, > stopped)"
  echo "$name: a $stop_s-s SIGSTOP $(cut -d' ' -f2 "$out/$name-b.stopped") s after the sim ran, 0 lockstep timeouts, the same CSV (wall $wall s)"
}

study controller autonomous thesis_lockstep
run controller "$out/controller-a" "$domain_a"
run controller "$out/controller-b" "$domain_b" usar_controller
check_same controller

study operator teleoperated thesis_lockstep
run operator "$out/operator-a" "$domain_a"
run operator "$out/operator-b" "$domain_b" usar_operator
check_same operator

# The control: a live peer silent past the wedged bound is a named failure, not a timeout.
study wedged autonomous "$out/wedged_3s.yaml"
run wedged "$out/wedged-b" "$domain_b" usar_controller || true
[ -f "$out/wedged-b.stopped" ] || fail "control: the controller was never stopped (see $out/wedged-b.log)"
# On failure: when the stop landed (s after the sim ran), the trial's own line and wall time,
# and the ends of the runner's and the sim's logs (this control failed twice without them).
grep -qs "lockstep wedged" "$out"/wedged-b/logs/*/sim.log ||
  fail "control: a controller stopped for $stop_s s past a 3-s wedged bound did not fail the run as wedged (stop $(cut -d' ' -f2 "$out/wedged-b.stopped") s after the sim ran; trial: $(grep -ho 'failed=[0-9]*\|lockstep_timeouts=[0-9]*\| wall_s=[0-9.]*' "$out"/wedged-b/trials/*.csv 2>/dev/null | tr '\n' ' '); runner: $(tail -5 "$out/wedged-b.log" 2>/dev/null); sim.log: $(tail -5 "$out"/wedged-b/logs/*/sim.log 2>/dev/null))"
echo "control: the same stop past a 3-s wedged bound: 'lockstep wedged' ($(grep -ho 'lockstep wedged[^;]*' "$out"/wedged-b/logs/*/sim.log | head -1))"
