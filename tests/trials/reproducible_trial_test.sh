#!/usr/bin/env bash
# Lockstep trials are reproducible: two runs of the same trials (same world,
# same seed; on different DDS domains) give identical metrics at every sample,
# for each control system. The sim and controllers are deterministic in
# lockstep; what this checks is that nothing outside the barrier leaks process
# timing into the robots (the victim registry is applied at a fixed tick after
# the bridge's decision), into the simulated operator (it decides at fixed
# ticks on a view complete through them, the intervention service takes its
# inputs in tick order, and the sim waits for the operator's commands to be
# applied) or into the metrics (taken at truth-tick boundaries, interactions
# as counted by each row's tick). Checked for both studies' systems: today's
# (lockstep) and the thesis's (thesis_lockstep: stall contact, its drive).
# Then the whole files: both runs give the same study digest (trials/tools/csv_digest.sh).
set -euo pipefail
runner="$1" out="$2" domain_a="$3" domain_b="$4"
here="$(cd "$(dirname "$0")" && pwd)"
root="$out"
rm -rf "$root"
fail() { echo "FAIL: $*" >&2; exit 1; }
for profile in lockstep thesis_lockstep; do
out="$root/$profile"
mkdir -p "$out"
cat > "$out/study.yaml" <<YAML
description: "reproducibility check: one 10 % world, the three systems, 90 sim seconds, no early halt"
coverage_levels: [0.10]
worlds_per_level: 1
candidates_per_level: 3
control_systems: [autonomous, teleoperated, blending]
robots: [3]
duration_s: 90
halt_coverage: 0.99
sample_period_s: 30
parallel: 1
trial_timeout_s: 120
operator: $here/../../trials/config/operator.yaml
profile: $profile
YAML
"$runner" --study "$out/study.yaml" --out "$out/a" --domains "$domain_a" --keep-logs > "$out/a.log" 2>&1
"$runner" --study "$out/study.yaml" --out "$out/b" --domains "$domain_b" --keep-logs > "$out/b.log" 2>&1
n=0
for a in "$out"/a/trials/*.csv; do
  b="$out/b/trials/$(basename "$a")"
  [ -f "$b" ] || fail "the second run has no $(basename "$a")"
  grep -q 'failed=0' "$a" && grep -q 'failed=0' "$b" || fail "a trial failed (see $out/a.log, $out/b.log)"
  rows=$(grep -vc '^#' "$a")
  [ "$rows" -ge 4 ] || fail "expected a header and at least 3 samples in $(basename "$a"), found $rows lines"
  if ! diff <(grep -v '^#' "$a") <(grep -v '^#' "$b"); then
    fail "two runs of the same trial $(basename "$a") differ (above: < first run, > second)"
  fi
  n=$((n + 1))
done
[ "$n" -eq 3 ] || fail "expected 3 trials (autonomous, teleoperated, blending), found $n"
# The whole files too, headers included but their wall time: the study digest of both runs.
digest_a="$("$here/../../trials/tools/csv_digest.sh" "$out/a")"
digest_b="$("$here/../../trials/tools/csv_digest.sh" "$out/b")"
[ "$digest_a" = "$digest_b" ] ||
  fail "the two runs' samples agree but their study digests differ (trials/tools/csv_digest.sh: $digest_a; $digest_b): a header differs beyond wall_s"
grep -q 'operator_commands=[1-9]' "$out"/a/trials/*teleoperated*.csv ||
  fail "the teleoperated trial's operator sent no command: there was nothing of it to reproduce"
echo "reproducible ($profile): $n trials, each identical sample for sample in two runs; $digest_a"
done
