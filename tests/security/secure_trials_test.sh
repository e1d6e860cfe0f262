#!/usr/bin/env bash
# Secure trials (issue 18; docs/trials.md, "Secure trials"): DDS Security does not change what
# the robots do, and the secure trial really is secure.
#   1. One blending trial (every process of a trial: sim, controller, intervention, bridge, the
#      simulated operator, the runner) on the plain system and under `usar_trials --secure`:
#      byte-identical trial CSVs (trials/tools/csv_digest.sh, wall time aside).
#   2. An unauthenticated reader of every topic (usar_record_dds on the plain profile) on the
#      secure trial's domain receives nothing while it runs; the control: the same reader on
#      the plain trial's domain receives its samples.
#   3. Fast DDS 2.9.1 now and then never completes a secure handshake (docs/security.md, "Open:
#      secure participants that never converge"); the runner then fails the trial saying so.
#      Such a secure run is made again with new participants, as the secure system tests do, but
#      up to twice: a trial's six secure participants join at once and meet the stall in about 4
#      of 10 runs here (docs/security.md); every check above applies to the run that is kept.
set -euo pipefail
bin="$1" out="$2" plain_domain="$3" secure_domain="${USAR_DOMAIN:?USAR_DOMAIN, set by usar_test DDS}"
unset USAR_DOMAIN  # it would override every --domain below
here="$(cd "$(dirname "$0")" && pwd)"
root="$here/../.."
fail() { echo "FAIL: $*" >&2; exit 1; }
rm -rf "$out"
mkdir -p "$out"
cat > "$out/study.yaml" <<YAML
description: "secure trials check: one 10 % world, the blending system (every process), 40 sim seconds"
coverage_levels: [0.10]
worlds_per_level: 1
candidates_per_level: 3
control_systems: [blending]
robots: [3]
duration_s: 40
halt_coverage: 0.99
sample_period_s: 20
parallel: 1
trial_timeout_s: 120
operator: $root/trials/config/operator.yaml
profile: thesis_lockstep
YAML

outsider_pid=""
stop_outsider() { [ -z "$outsider_pid" ] || { kill -TERM "$outsider_pid" 2>/dev/null || true; wait "$outsider_pid" 2>/dev/null || true; outsider_pid=""; }; }
trap stop_outsider EXIT

# run NAME DOMAIN [--secure]: the study with an unauthenticated reader of every topic on DOMAIN;
# prints the samples that reader received.
run() {
  local name="$1" domain="$2"; shift 2
  "$bin/usar_record_dds" --profile lockstep --domain "$domain" > /dev/null 2> "$out/$name.outsider.log" &
  outsider_pid=$!
  # Its readers exist before the trial's first participant.
  for _ in $(seq 1 300); do grep -q "recording " "$out/$name.outsider.log" && break; sleep 0.1; done
  grep -q "recording " "$out/$name.outsider.log" || fail "the outsider did not start: $(cat "$out/$name.outsider.log")"
  local rc=0
  "$bin/usar_trials" --study "$out/study.yaml" --out "$out/$name" --domains "$domain" "$@" > "$out/$name.log" 2>&1 || rc=$?
  stop_outsider
  local n
  n="$(sed -n 's/.* \([0-9][0-9]*\) sample(s) on .*/\1/p' "$out/$name.outsider.log" | tail -1)"
  [ -n "$n" ] || fail "the outsider's log has no sample count: $(tail -5 "$out/$name.outsider.log")"
  echo "$n" > "$out/$name.outsider_samples"
  return $rc
}

t0=$SECONDS
# --digest: what each decision was made from, tick by tick, so that a secure CSV that differs says
# where (usar_lockstep_diff below).
run plain "$plain_domain" --digest || fail "the plain study failed: $(tail -20 "$out/plain.log")"
plain_seen="$(cat "$out/plain.outsider_samples")"
[ "$plain_seen" -gt 0 ] || fail "control: the unauthenticated reader received nothing from the plain trial ($out/plain.outsider.log)"

secure_ok=0
for attempt in 1 2 3; do
  name="secure$attempt"
  run "$name" "$secure_domain" --secure --keep-logs --digest || true  # the logs stay for a CSV that differs
  csv=("$out/$name"/trials/*.csv)
  [ -f "${csv[0]}" ] || fail "the secure study wrote no trial CSV: $(tail -20 "$out/$name.log")"
  if grep -q 'failed=0' "${csv[0]}"; then secure_ok=1; break; fi
  why="$(grep '^# failure' "${csv[0]}" || true)"
  # Only the known Fast DDS stall is retried; any other failure fails the test.
  if ! grep -q 'docs/security.md "Open: secure participants that never converge"' <<<"$why"; then
    fail "the secure trial failed: $why ($(tail -20 "$out/$name.log"))"
  fi
  echo "[ retry ] secure run $attempt hit the Fast DDS 2.9.1 handshake stall: $why"
  [ "$attempt" -lt 3 ] || fail "three times the secure trial hit the handshake stall: $why"
  # The runner failed it with rows withheld, never a wrong CSV.
  [ "$(grep -vc '^#' "${csv[0]}" || true)" -le 1 ] || fail "a trial failed for the stall but wrote rows: ${csv[0]}"
done
[ "$secure_ok" -eq 1 ] || fail "no secure run completed"

# 2. Nothing of the secure trial reached the unauthenticated reader.
secure_seen="$(cat "$out/$name.outsider_samples")"
[ "$secure_seen" -eq 0 ] ||
  fail "an unauthenticated reader received $secure_seen samples from the secure trial ($out/$name.outsider.log)"
# Each process joined with its own identity from the study's kit; the plain trial with none.
kit="$out/$name/security"
for id in sim intervention bridge trials trials_operator trials_controller_3; do
  [ -f "$kit/identities/$id/cert.pem" ] || fail "the trials kit has no identity $id ($kit)"
done
[ "$(cat "$kit/identities/trials_controller_3/robots" | tr '\n' ,)" = "robot_1,robot_2,robot_3," ] ||
  fail "trials_controller_3's grant is not exactly the world's robots: $(cat "$kit/identities/trials_controller_3/robots")"

# Ground truth: the simulated operator's identity may not read it, the runner's may (control).
truth_reader() {
  "$bin/usar_record_dds" --profile lockstep --domain "$secure_domain" --set dds.transport=udp \
    --set "dds.security.dir=$kit" --set "dds.security.identity=$1" --topics rt/usar/truth/robots --duration 1 \
    > /dev/null 2> "$out/truth_reader_$1.log"
}
! truth_reader trials_operator || fail "trials_operator could read ground truth ($out/truth_reader_trials_operator.log)"
grep -q "does not allow" "$out/truth_reader_trials_operator.log" ||
  fail "trials_operator's truth reader failed, but not on its grant: $(tail -3 "$out/truth_reader_trials_operator.log")"
truth_reader trials || fail "control: the runner's identity could not read ground truth: $(tail -3 "$out/truth_reader_trials.log")"

# 1. The robots did the same: the same rows and headers (wall time aside).
plain_digest="$("$root/trials/tools/csv_digest.sh" "$out/plain")"
secure_digest="$("$root/trials/tools/csv_digest.sh" "$out/$name")"
if [ "$plain_digest" != "$secure_digest" ]; then
  diff <(grep -v '^#' "$out"/plain/trials/*.csv) <(grep -v '^#' "$out/$name"/trials/*.csv) || true
  [ ! -x "$bin/usar_lockstep_diff" ] || "$bin/usar_lockstep_diff" "$out/plain" "$out/$name" || true
  fail "the secure trial's CSV differs from the plain one (csv_digest.sh: plain $plain_digest; secure $secure_digest)"
fi
rows="$(grep -vc '^#' "$out"/plain/trials/*.csv)"
[ "$rows" -ge 3 ] || fail "expected a header and at least 2 samples, found $rows lines"
grep -q 'operator_commands=[1-9]' "$out"/plain/trials/*.csv || fail "the operator sent no command: nothing of it was compared"
echo "[ measured ] plain and secure trial CSVs identical ($secure_digest); the outsider received $plain_seen samples" \
     "from the plain trial, $secure_seen from the secure one; secure runs: $attempt; $((SECONDS - t0)) s"
