#!/usr/bin/env bash
# A lockstep operator trial does not depend on the machine's load: one teleoperated trial (a 15 %
# world, a few sim-minutes) run twice, the second beside busy loops that take every core (at this
# test's own nice level, killed at the end), gives the same CSV row for row and the same header
# (but wall_s). Every input a lockstep decision reads must be waited for by tick or durable deep
# enough; what read by wall time instead (the bridge's fleet online flag, its reply timeout and
# joystick idleness, liveliness leases, the runner's truth window) made such runs differ
# (docs/trials.md, "Determinism under load"). Both runs write their lockstep digests
# (usar_trials --digest); on a difference usar_lockstep_diff names the first tick and input.
#
#   lockstep_load_test.sh USAR_TRIALS USAR_LOCKSTEP_DIFF OUT DOMAIN_A DOMAIN_B [DURATION_S]
set -euo pipefail
runner="$1" differ="$2" out="$3" domain_a="$4" domain_b="$5" duration="${6:-240}"
here="$(cd "$(dirname "$0")" && pwd)"
rm -rf "$out"
mkdir -p "$out"
fail() { echo "FAIL: $*" >&2; exit 1; }
loads=()
stop_load() { for p in "${loads[@]}"; do kill "$p" 2>/dev/null || true; done; loads=(); }
trap stop_load EXIT
cat > "$out/study.yaml" <<YAML
description: "load check: one 15 % world, teleoperated, ${duration} sim seconds, no early halt"
coverage_levels: [0.15]
worlds_per_level: 1
candidates_per_level: 20
first_seed: 1
selection_band: 2
control_systems: [teleoperated]
robots: [3]
real_victims: 10
negative_victims: 5
duration_s: ${duration}
halt_coverage: 0.99
sample_period_s: 30
parallel: 1
trial_timeout_s: 300
operator: $here/../../trials/config/operator.yaml
profile: thesis_lockstep
YAML
"$runner" --study "$out/study.yaml" --out "$out/a" --domains "$domain_a" --digest > "$out/a.log" 2>&1 ||
  fail "the first run failed (see $out/a.log)"
# The load: one busy loop per core and one more, at this test's own priority (ctest's nice level).
cores=$(nproc)
for _ in $(seq 0 "$cores"); do
  sh -c 'while :; do :; done' &
  loads+=($!)
done
"$runner" --study "$out/study.yaml" --out "$out/b" --domains "$domain_b" --digest > "$out/b.log" 2>&1 ||
  fail "the second run (under load) failed (see $out/b.log)"
stop_load
n=0
for a in "$out"/a/trials/*.csv; do
  name="$(basename "$a")"
  b="$out/b/trials/$name"
  [ -f "$b" ] || fail "the second run has no $name"
  grep -q 'failed=0' "$a" && grep -q 'failed=0' "$b" || fail "a trial failed (see $out/a.log, $out/b.log)"
  rows=$(grep -vc '^#' "$a")
  [ "$rows" -ge 5 ] || fail "expected a header and at least 4 samples in $name, found $rows lines"
  grep -q 'operator_commands=[1-9]' "$a" || fail "the operator sent no command in $name: nothing to reproduce"
  if ! diff <(sed -E 's/ wall_s=[0-9.]+//' "$a") <(sed -E 's/ wall_s=[0-9.]+//' "$b"); then
    "$differ" "$out/a" "$out/b" >&2 || true
    fail "$name differs between the unloaded run and the loaded one (above: < unloaded, > loaded)"
  fi
  n=$((n + 1))
done
[ "$n" -eq 1 ] || fail "expected 1 trial, found $n"
# The digests agree too (the operator's every view and command, the sim's every tick).
"$differ" "$out/a" "$out/b" || fail "the CSVs agree but the lockstep digests differ (above)"
echo "load-independent: $name identical with and without $((cores + 1)) busy loops ($(grep -o 'wall_s=[0-9.]*' "$a") vs $(grep -o 'wall_s=[0-9.]*' "$b"))"
